#pragma once
// Binary (de)serialization of a built kd-tree, so that a tree and the data computed on it
// (LVB bits) can be saved and reused. Little-endian host layout; not a portable exchange format.

#include <cstdint>
#include <string>
#include <vector>

#include "lvbrt/accel/kdtree.h"

namespace lvbrt {

/// Appends the tree to `out`.
void write_kdtree(const KdTree& tree, std::vector<std::uint8_t>& out);

/// Reads a tree written by write_kdtree from bytes[pos...], advancing pos. Throws InputError
/// naming `file` when the data is truncated or inconsistent.
KdTree read_kdtree(const std::vector<std::uint8_t>& bytes, std::size_t& pos, const std::string& file);

/// FNV-1a over the triangle corners: identifies the geometry a tree was built for.
std::uint64_t triangles_fingerprint(std::span<const TriangleVertices> triangles);

/// Little helpers shared by the binary formats built on top of this one.
namespace binio {
void put_bytes(std::vector<std::uint8_t>& out, const void* data, std::size_t n);
template <class T>
void put(std::vector<std::uint8_t>& out, const T& v) {
  put_bytes(out, &v, sizeof v);
}
template <class T>
void put_vector(std::vector<std::uint8_t>& out, const std::vector<T>& v) {
  put<std::uint64_t>(out, v.size());
  put_bytes(out, v.data(), v.size() * sizeof(T));
}
void get_bytes(const std::vector<std::uint8_t>& in, std::size_t& pos, void* data, std::size_t n, const std::string& file);
template <class T>
T get(const std::vector<std::uint8_t>& in, std::size_t& pos, const std::string& file) {
  T v;
  get_bytes(in, pos, &v, sizeof v, file);
  return v;
}
template <class T>
std::vector<T> get_vector(const std::vector<std::uint8_t>& in, std::size_t& pos, const std::string& file) {
  const auto n = get<std::uint64_t>(in, pos, file);
  if (n > (in.size() - pos) / sizeof(T)) get_bytes(in, pos, nullptr, in.size() + 1, file);  // reports truncation
  std::vector<T> v(n);
  get_bytes(in, pos, v.data(), n * sizeof(T), file);
  return v;
}
}  // namespace binio

}  // namespace lvbrt
