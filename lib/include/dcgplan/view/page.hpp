#pragma once
// The self-contained HTML viewer page (docs/viewer.md): one file with three.js, its orbit
// controls, the page's own script and the scene's data inlined, so that it opens from disk with no
// network.
//
//   const view::ThreeJs three = view::loadThreeJs();          // Debian's libjs-three
//   const std::string html = view::viewerPage(result, view::buildScene(result), three, {});
//   view::writeFileAtomically("plan.html", html);

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "dcgplan/core/atomic_file.hpp"
#include "dcgplan/io/result_data.hpp"
#include "dcgplan/view/scene.hpp"

namespace dcgplan::view {

// three.js and its OrbitControls, as shipped by Debian's libjs-three.
struct ThreeJs {
  std::string library;         // three.min.js
  std::string orbit_controls;  // examples/js/controls/OrbitControls.js
};

// The folder read by loadThreeJs(): $DCGPLAN_THREE_DIR if set, else the folder found when dcgplan
// was configured (/usr/share/javascript/three on Debian).
std::filesystem::path threeJsFolder();

// A dependency of the page is not installed.
class MissingDependency : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads three.min.js and examples/js/controls/OrbitControls.js from `folder`. Throws
// MissingDependency naming the missing file and the package that provides it.
ThreeJs loadThreeJs(const std::filesystem::path& folder = threeJsFolder());

struct PageOptions {
  std::string title;                   // default: the scenario's name
  std::optional<std::string> verdict;  // the verifier's verdict; "not verified" when not given
  bool verdict_ok = false;
};

// The whole page. The scene's data is embedded as JSON with base64 Float32/Uint32 arrays.
std::string viewerPage(const ResultFile& result, const AnimatedScene& scene, const ThreeJs& three,
                       const PageOptions& options = {});

// Pages and exports are written as the result file is (core/atomic_file.hpp).
using ::dcgplan::writeFileAtomically;

// Standard base64 (RFC 4648, with padding).
std::string base64(const void* data, std::size_t size);

}  // namespace dcgplan::view
