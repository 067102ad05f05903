// Where the suite's own data lives (plot scripts in experiments/ and bench/, the scenes of the render sheets), so
// that a copied experiment file and an installed binary find them without the source tree or the current folder.
#pragma once

#include <filesystem>

namespace stochspec {

// The first of: $STOCHSPEC_DATA_DIR; <prefix>/share/stochspec next to the running binary (`cmake --install`);
// the source tree this binary was built from.
std::filesystem::path suiteDataDir();

}  // namespace stochspec
