#include "lvbrt/accel/kdtree_io.h"

#include <cstring>

#include "lvbrt/base/error.h"

namespace lvbrt {

namespace binio {

void put_bytes(std::vector<std::uint8_t>& out, const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  out.insert(out.end(), p, p + n);
}

void get_bytes(const std::vector<std::uint8_t>& in, std::size_t& pos, void* data, std::size_t n, const std::string& file) {
  if (n > in.size() - pos) throw InputError(FileLoc{file, 0}, "truncated file");
  if (n) std::memcpy(data, in.data() + pos, n);
  pos += n;
}

void put_string(std::vector<std::uint8_t>& out, const std::string& s) {
  put<std::uint64_t>(out, s.size());
  put_bytes(out, s.data(), s.size());
}

std::string get_string(const std::vector<std::uint8_t>& in, std::size_t& pos, const std::string& file) {
  const auto n = get<std::uint64_t>(in, pos, file);
  if (n > in.size() - pos) throw InputError(FileLoc{file, 0}, "truncated file");
  std::string s(reinterpret_cast<const char*>(in.data() + pos), n);
  pos += n;
  return s;
}

}  // namespace binio

class KdTreeSerializer {
 public:
  static void write(const KdTree& t, std::vector<std::uint8_t>& out) {
    using namespace binio;
    put(out, t.config_);
    put(out, t.bounds_);
    put(out, t.confirm_tolerance_);
    put(out, t.stats_);
    put_vector(out, t.nodes_);
    put_vector(out, t.indices_);
    put_vector(out, t.leaves_);
    put_vector(out, t.leaf_of_node_);
    put_vector(out, t.triangles_);
  }

  static KdTree read(const std::vector<std::uint8_t>& in, std::size_t& pos, const std::string& file) {
    using namespace binio;
    KdTree t;
    t.config_ = get<KdTreeConfig>(in, pos, file);
    t.bounds_ = get<Aabbf>(in, pos, file);
    t.confirm_tolerance_ = get<float>(in, pos, file);
    t.stats_ = get<KdTreeStats>(in, pos, file);
    t.nodes_ = get_vector<KdNode>(in, pos, file);
    t.indices_ = get_vector<std::uint32_t>(in, pos, file);
    t.leaves_ = get_vector<KdLeaf>(in, pos, file);
    t.leaf_of_node_ = get_vector<std::uint32_t>(in, pos, file);
    t.triangles_ = get_vector<TriangleVertices>(in, pos, file);
    validate(t, file);
    return t;
  }

 private:
  // Every index the traversal follows must stay in range, so a damaged file fails here.
  static void validate(const KdTree& t, const std::string& file) {
    const auto bad = [&](const char* what) { throw InputError(FileLoc{file, 0}, std::string("corrupt kd-tree: ") + what); };
    if (t.leaf_of_node_.size() != t.nodes_.size()) bad("node tables differ in size");
    for (std::size_t i = 0; i < t.nodes_.size(); ++i) {
      const KdNode& n = t.nodes_[i];
      if (n.is_leaf()) {
        if (std::uint64_t(n.first_triangle()) + n.triangle_count() > t.indices_.size()) bad("leaf list out of range");
        if (t.leaf_of_node_[i] >= t.leaves_.size()) bad("leaf id out of range");
      } else if (n.above_child() <= i || n.above_child() >= t.nodes_.size() || i + 1 >= t.nodes_.size()) {
        bad("child index out of range");
      }
    }
    for (std::uint32_t idx : t.indices_)
      if (idx >= t.triangles_.size()) bad("triangle index out of range");
    // Traversal stacks hold 64 entries: reject deeper trees (children always follow parents,
    // so this walk terminates).
    if (t.nodes_.empty()) return;
    std::vector<std::pair<std::uint32_t, int>> stack{{0u, 0}};
    while (!stack.empty()) {
      const auto [i, depth] = stack.back();
      stack.pop_back();
      if (depth > 60) bad("deeper than 60 levels");
      const KdNode& n = t.nodes_[i];
      if (n.is_leaf()) continue;
      stack.push_back({i + 1, depth + 1});
      stack.push_back({n.above_child(), depth + 1});
    }
  }
};

void write_kdtree(const KdTree& tree, std::vector<std::uint8_t>& out) { KdTreeSerializer::write(tree, out); }

KdTree read_kdtree(const std::vector<std::uint8_t>& bytes, std::size_t& pos, const std::string& file) {
  return KdTreeSerializer::read(bytes, pos, file);
}

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

std::uint64_t triangles_fingerprint(std::span<const TriangleVertices> triangles) {
  return fnv1a(triangles.data(), triangles.size() * sizeof(TriangleVertices)) ^ triangles.size();
}

std::uint64_t kdtree_fingerprint(const KdTree& tree) {
  const auto& nodes = tree.nodes();
  const auto& indices = tree.triangle_indices();
  const std::uint64_t counts[2] = {nodes.size(), indices.size()};
  std::uint64_t h = fnv1a(counts, sizeof counts);
  h = fnv1a(nodes.data(), nodes.size() * sizeof(KdNode), h);
  h = fnv1a(indices.data(), indices.size() * sizeof(std::uint32_t), h);
  return h ^ triangles_fingerprint(tree.triangles());
}

}  // namespace lvbrt
