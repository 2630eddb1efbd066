#include "granflow/app/FileDigest.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <vector>

#include "granflow/app/InputError.hpp"

namespace granflow::app {

std::string fileDigest(const std::filesystem::path& file) {
  std::vector<std::filesystem::path> parts{file};
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".shp")
    for (const char* side : {".shx", ".dbf", ".prj"}) {
      std::filesystem::path p = file;
      p.replace_extension(side);
      if (std::filesystem::exists(p)) parts.push_back(p);
    }
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64 offset basis
  std::uintmax_t bytes = 0;
  std::vector<char> buf(1 << 16);
  for (const auto& p : parts) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw InputError(p.string() + ": cannot read");
    while (in) {
      in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      const std::streamsize n = in.gcount();
      for (std::streamsize k = 0; k < n; ++k) {
        h ^= static_cast<unsigned char>(buf[static_cast<std::size_t>(k)]);
        h *= 1099511628211ull;  // FNV prime
      }
      bytes += static_cast<std::uintmax_t>(n);
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + hex + ", " + std::to_string(bytes) + " bytes";
}

}  // namespace granflow::app
