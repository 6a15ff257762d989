#include "sim/world.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>

#include "sim/collision.hpp"
#include "sim/error.hpp"

#ifndef TANGLE_SOURCE_DIR
#define TANGLE_SOURCE_DIR "."
#endif

namespace tangle::sim {
namespace {

// MuJoCo's messages span lines (e.g. "XML parse error 14:\nError=... Line number=3: ...\n"), but
// every tangle error is one line: fold each line break (and the space around it) into one space.
std::string oneLine(const char* msg) {
  std::string out;
  bool pendingBreak = false;
  for (const char* c = msg; *c; ++c) {
    if (*c == '\n' || *c == '\r') {
      pendingBreak = true;
      while (!out.empty() && (out.back() == ' ' || out.back() == '\t')) out.pop_back();
    } else if (pendingBreak && (*c == ' ' || *c == '\t')) {
      continue;
    } else {
      if (pendingBreak && !out.empty()) out += ' ';
      pendingBreak = false;
      out += *c;
    }
  }
  return out;
}

void throwingError(const char* msg) { throw MujocoError("MuJoCo error: " + oneLine(msg)); }

thread_local int quietContactFull = 0;  // QuietContactFullWarning scopes alive on this thread

// MuJoCo's text for mjWARN_CONTACTFULL up to its number ("... nconmax above "), taken from
// MuJoCo itself so it follows the library version.
bool isContactFullWarning(const char* msg) {
  static const std::string prefix = [] {
    const std::string text = mju_warningText(mjWARN_CONTACTFULL, 987654321);
    return text.substr(0, text.find("987654321"));
  }();
  return !prefix.empty() && std::string(msg).rfind(prefix, 0) == 0;
}

void loggingWarning(const char* msg) {
  if (quietContactFull > 0 && isContactFullWarning(msg)) return;
  std::fprintf(stderr, "tangle: MuJoCo warning: %s\n", oneLine(msg).c_str());
}

// The model path must name a regular file (readTextFile in modelgen says the same).
void requireRegularFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "", "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "", "not a regular file");
}

}  // namespace

void installMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throwingError;
    mju_user_warning = loggingWarning;
    setContactPrefilter(true);
  });
}

ModelPtr loadModel(const std::string& path) {
  installMujocoHandlers();
  requireRegularFile(path);
  char err[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  if (!m) throw InputError(path, "", err[0] ? oneLine(err) : "MuJoCo could not load the model");
  return ModelPtr(m);
}

ModelPtr loadModelWithExtras(const std::string& basePath, const std::string& worldbodyXml,
                             const std::string& where) {
  namespace fs = std::filesystem;
  requireRegularFile(basePath);
  char tmpl[] = "/tmp/tangle-model-XXXXXX";
  if (!mkdtemp(tmpl)) throw InputError(where, "", "cannot create a temporary folder");
  const fs::path dir(tmpl);
  struct Cleanup {
    fs::path d;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(d, ec);
    }
  } cleanup{dir};
  const fs::path base(basePath);
  fs::copy(base.parent_path(), dir / "m", fs::copy_options::recursive);
  const fs::path wrapper = dir / "m" / ("tangle_extras_" + base.filename().string());
  {
    std::ofstream out(wrapper);
    out << "<mujoco>\n  <include file=\"" << base.filename().string() << "\"/>\n  <worldbody>\n"
        << worldbodyXml << "  </worldbody>\n</mujoco>\n";
  }
  installMujocoHandlers();
  char err[1024] = "";
  mjModel* m = mj_loadXML(wrapper.c_str(), nullptr, err, sizeof err);
  if (!m) throw InputError(where, "obstacles", "MuJoCo rejected the model: " + oneLine(err));
  return ModelPtr(m);
}

QuietContactFullWarning::QuietContactFullWarning() { ++quietContactFull; }
QuietContactFullWarning::~QuietContactFullWarning() { --quietContactFull; }

ModelPtr copyModel(const mjModel* m) {
  installMujocoHandlers();
  mjModel* c = mj_copyModel(nullptr, m);
  if (!c) throw MujocoError("mj_copyModel failed");
  return ModelPtr(c);
}

DataPtr makeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  if (!d) throw MujocoError("mj_makeData failed");
  return DataPtr(d);
}

int requireId(const mjModel* m, mjtObj type, const std::string& name, const std::string& where) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    const char* kind = type == mjOBJ_BODY    ? "body"
                       : type == mjOBJ_JOINT ? "joint"
                       : type == mjOBJ_SITE  ? "site"
                       : type == mjOBJ_GEOM  ? "geom"
                       : type == mjOBJ_ACTUATOR ? "actuator"
                       : type == mjOBJ_CAMERA   ? "camera"
                                                : "object";
    throw InputError(where, std::string(kind) + " '" + name + "'", "not found in the model");
  }
  return id;
}

std::string sourcePath(const std::string& relative) {
  return (std::filesystem::path(TANGLE_SOURCE_DIR) / relative).string();
}

}  // namespace tangle::sim
