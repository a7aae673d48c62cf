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

/// FNV-1a (64-bit) over `n` bytes, continuing from `h`: the one hash behind the binary
/// formats' identities (the fingerprints below) and checksums (visibility/class_file.h).
inline constexpr std::uint64_t kFnv1aStart = 1469598103934665603ULL;
std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = kFnv1aStart);

/// FNV-1a over the triangle corners: identifies the geometry a tree was built for.
std::uint64_t triangles_fingerprint(std::span<const TriangleVertices> triangles);

/// Identifies a built tree: FNV-1a over its nodes (split planes, children, leaf lists'
/// offsets), its leaf lists and its triangles. The build is deterministic, so equal triangles
/// and equal parameters give equal fingerprints; other parameters give another tree.
std::uint64_t kdtree_fingerprint(const KdTree& tree);

/// Little helpers shared by the binary formats built on top of this one.
namespace binio {
void put_bytes(std::vector<std::uint8_t>& out, const void* data, std::size_t n);
template <class T>
void put(std::vector<std::uint8_t>& out, const T& v) {
  put_bytes(out, &v, sizeof v);
}
/// A string as its length (u64) and bytes.
void put_string(std::vector<std::uint8_t>& out, const std::string& s);
template <class T>
void put_vector(std::vector<std::uint8_t>& out, const std::vector<T>& v) {
  put<std::uint64_t>(out, v.size());
  put_bytes(out, v.data(), v.size() * sizeof(T));
}
void get_bytes(const std::vector<std::uint8_t>& in, std::size_t& pos, void* data, std::size_t n, const std::string& file);
std::string get_string(const std::vector<std::uint8_t>& in, std::size_t& pos, const std::string& file);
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
