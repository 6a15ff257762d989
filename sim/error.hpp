#pragma once
// Errors that carry where they came from, so every tool can print one line and exit 2.
#include <stdexcept>
#include <string>

namespace tangle {

// Bad input: a file (or command-line flag) whose content we reject. `where` names the file,
// `field` the offending key or element ("" when the whole file is at fault).
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, std::string field, const std::string& reason)
      : std::runtime_error(format(where, field, reason)),
        where_(std::move(where)),
        field_(std::move(field)) {}

  const std::string& where() const { return where_; }
  const std::string& field() const { return field_; }

 private:
  static std::string format(const std::string& where, const std::string& field,
                            const std::string& reason) {
    std::string s = where;
    if (!field.empty()) s += ": " + field;
    return s + ": " + reason;
  }
  std::string where_, field_;
};

// MuJoCo called mju_error: an internal failure, not the user's input.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// CollisionChecker found more contacts than the model's <size nconmax> holds (MuJoCo dropped
// some, so a colliding state could look free). Thrown where the model's file is unknown; a tool
// that knows it reports InputError(file, "size/nconmax", ...) instead (apps/cmd_check.cpp).
class ContactBufferFull : public MujocoError {
 public:
  explicit ContactBufferFull(int capacity)
      : MujocoError("contact buffer full (room for " + std::to_string(capacity) +
                    " contacts): raise <size nconmax> in the model"),
        capacity_(capacity) {}
  int capacity() const { return capacity_; }  // the model's nconmax

 private:
  int capacity_;
};

}  // namespace tangle
