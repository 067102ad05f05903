#include "io/npy.h"

#include <cstdio>
#include <numeric>
#include <string>

#include "common/error.h"
#include "io/atomic_file.h"

namespace stochspec {

void writeNpyFloat32(const std::filesystem::path& path, const std::vector<float>& data, const std::vector<int>& shape) {
  if (std::accumulate(shape.begin(), shape.end(), std::size_t(1), [](std::size_t a, int b) { return a * b; }) !=
      data.size())
    throw Error(Exit::internal, "writeNpyFloat32: shape does not match the data");
  std::string dims;
  for (int d : shape) dims += std::to_string(d) + ",";
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + dims + "), }";
  // Magic (6) + version (2) + header length (2) + header, padded with spaces to a multiple of 64, ending in \n.
  header.append(63 - (10 + header.size()) % 64, ' ');
  header += '\n';
  std::string bytes = "\x93NUMPY";
  bytes += '\x01';
  bytes += '\x00';
  bytes += char(header.size() & 0xff);
  bytes += char(header.size() >> 8);
  bytes += header;
  bytes.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(float));
  writeTextFile(path, bytes);
}

}  // namespace stochspec
