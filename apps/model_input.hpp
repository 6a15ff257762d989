#pragma once
// The model file of `tangle check` and `tangle snapshot`: an MJCF, or a URDF that MuJoCo imports
// itself. MuJoCo's URDF import accepts files that urdfdom and `tangle urdf2mjcf` reject (a
// revolute joint without <limit>, lower > upper), so a URDF is first validated with the
// project's urdfdom loader: such a file fails as it does in urdf2mjcf, one line and exit 2.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "modelgen/urdf_chain.hpp"
#include "sim/error.hpp"
#include "sim/world.hpp"

namespace tangle::apps {

// A URDF: the extension is .urdf (any case), or the root element is <robot> (how MuJoCo tells).
inline bool isUrdfModel(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".urdf") return true;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;  // loadModel says why
  std::ifstream in(path, std::ios::binary);
  const std::string s{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::size_t i = s.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;  // UTF-8 byte order mark
  for (;;) {  // skip the prolog: white space, <?xml ...?>, <!-- ... -->, <!DOCTYPE ...>
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    const char* close = s.compare(i, 2, "<?") == 0     ? "?>"
                        : s.compare(i, 4, "<!--") == 0 ? "-->"
                        : s.compare(i, 2, "<!") == 0   ? ">"
                                                       : nullptr;
    if (!close) break;
    const std::size_t end = s.find(close, i + 2);
    if (end == std::string::npos) return false;
    i = end + std::char_traits<char>::length(close);
  }
  if (s.compare(i, 6, "<robot") != 0) return false;
  return i + 6 == s.size() || std::isspace(static_cast<unsigned char>(s[i + 6])) ||
         s[i + 6] == '>' || s[i + 6] == '/';
}

// urdfdom's parse (modelgen::loadUrdfFile) plus the joint-limit rules of urdf2mjcf, with the
// same messages. Throws InputError(path, ...).
inline void validateUrdf(const std::string& path) {
  const urdf::ModelInterfaceSharedPtr model = modelgen::loadUrdfFile(path);
  for (const auto& [name, joint] : model->joints_)  // by name: the first bad one is stable
    modelgen::requireJointLimits(*joint, path);
}

// sim::loadModel, after validateUrdf when the file is a URDF.
inline sim::ModelPtr loadModelInput(const std::string& path) {
  if (isUrdfModel(path)) validateUrdf(path);
  return sim::loadModel(path);
}

}  // namespace tangle::apps
