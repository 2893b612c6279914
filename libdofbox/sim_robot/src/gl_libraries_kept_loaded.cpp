#include "gl_libraries_kept_loaded.hpp"

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>

#include <string>
#include <vector>
#endif

namespace dofbox::detail {

#if defined(__SANITIZE_ADDRESS__)
namespace {

bool is_gl_library(const std::string& path) {
  const std::string file = path.substr(path.find_last_of('/') + 1);
  return file.rfind("libGL", 0) == 0 || file.rfind("libEGL", 0) == 0 || file.rfind("libglapi", 0) == 0 ||
         file.find("_dri.so") != std::string::npos || file.rfind("libgallium", 0) == 0;
}

}  // namespace

void keep_gl_libraries_loaded_for_leak_check() {
  std::vector<std::string> paths;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) {
        if (info->dlpi_name != nullptr && is_gl_library(info->dlpi_name)) {
          static_cast<std::vector<std::string>*>(out)->emplace_back(info->dlpi_name);
        }
        return 0;
      },
      &paths);
  // dlopen outside the iteration (which holds the loader's lock). RTLD_NOLOAD: only
  // what is loaded already; the extra reference is never closed, on purpose.
  for (const std::string& path : paths) dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}
#else
void keep_gl_libraries_loaded_for_leak_check() {}
#endif

}  // namespace dofbox::detail
