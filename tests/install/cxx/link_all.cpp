// Links every imported target of find_package(hfx) and calls into each library.
#include <cstdio>

#include "hfx/color.h"
#include "hfx/hfx.h"
#include "hfx/version.h"

int main() {
  std::printf("hfx %s, libhfx %s, config %s\n", HFX_VERSION_STRING, hfx_version_string(),
              hfx::color::bundled_config_path().c_str());
  return 0;
}
