#pragma once
// Build-internal (kdtree_build.cpp): a subtree written directly in the tree's final
// depth-first format, so the build allocates nothing per node or leaf and needs no pointer
// tree to flatten.
//
// Sequential parts of the build append to the writer they are given. A node whose children
// are built in parallel gives its above child a writer of its own and splices it in when both
// are done. Splicing moves segments and shifts two numbers per segment; the nodes themselves
// are copied (and their references relocated) exactly once, in write_to().

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <new>
#include <span>
#include <type_traits>
#include <vector>

#include "lvbrt/accel/kdtree.h"
#include "lvbrt/accel/kdtree_memory.h"

namespace lvbrt::kdbuild {

/// Memory for the chunks of one build's writers: 2 MiB blocks on transparent huge pages,
/// each thread carving 64 KiB chunks from a block of its own; all freed with the pool. The
/// written tree is tens of MB, and faulting it in 4 KiB pages cost more than writing it.
class ChunkPool {
 public:
  static constexpr std::size_t kChunkBytes = std::size_t{64} << 10;
  static constexpr std::size_t kBlockBytes = std::size_t{2} << 20;

  ChunkPool() = default;
  ChunkPool(const ChunkPool&) = delete;
  ChunkPool& operator=(const ChunkPool&) = delete;
  ~ChunkPool() {
    for (void* block : blocks_) std::free(block);
  }

  /// kChunkBytes of uninitialised memory, aligned for any element type; thread-safe.
  void* allocate_chunk() {
    Cursor& c = cursor_.local();
    if (c.next == c.end) {
      void* block = std::aligned_alloc(kBlockBytes, kBlockBytes);
      if (!block) throw std::bad_alloc();
      advise_huge_pages(block, kBlockBytes);
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        blocks_.push_back(block);
      }
      c.next = static_cast<std::byte*>(block);
      c.end = c.next + kBlockBytes;
    }
    void* chunk = c.next;
    c.next += kChunkBytes;
    return chunk;
  }

 private:
  struct Cursor {
    std::byte* next = nullptr;
    std::byte* end = nullptr;
  };
  tbb::enumerable_thread_specific<Cursor> cursor_;
  std::mutex mutex_;
  std::vector<void*> blocks_;
};

/// An append-only array in fixed-size chunks from a ChunkPool: growing never copies, and
/// memory is touched only as it is written.
template <class T>
class ChunkedArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  static constexpr std::size_t kChunk = ChunkPool::kChunkBytes / sizeof(T);

  explicit ChunkedArray(ChunkPool& pool) : pool_(&pool) {}

  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return chunks_[i / kChunk][i % kChunk]; }
  const T& operator[](std::size_t i) const { return chunks_[i / kChunk][i % kChunk]; }
  void push_back(const T& v) {
    // Elements are created here in uninitialised storage (T is trivially copyable).
    if (size_ % kChunk == 0) chunks_.push_back(static_cast<T*>(pool_->allocate_chunk()));
    std::construct_at(chunks_.back() + size_ % kChunk, v);
    ++size_;
  }
  /// Copies element i to out[i] for all i.
  void copy_to(T* out) const {
    for (std::size_t c = 0; c < chunks_.size(); ++c) {
      const std::size_t n = std::min(kChunk, size_ - c * kChunk);
      std::copy_n(chunks_[c], n, out + c * kChunk);
    }
  }

 private:
  ChunkPool* pool_;
  std::vector<T*> chunks_;  // owned by the pool
  std::size_t size_ = 0;
};

class SubtreeWriter {
 public:
  /// Where a placeholder inner node lies, to be filled in once its above child is known.
  struct Slot {
    std::size_t segment, node;
  };

  /// A writer whose chunks come from `pool`, which must outlive it.
  explicit SubtreeWriter(ChunkPool& pool) : pool_(&pool) {}

  /// Counts so far; the next node written gets index node_count() within this writer.
  std::uint32_t node_count() const { return node_count_; }

  Slot reserve_inner() {
    Segment& s = open_segment();
    s.nodes.push_back(KdNode{});
    ++node_count_;
    return {segments_.size() - 1, s.nodes.size() - 1};
  }
  /// Fills in a reserved node; its above child is the next node this writer gets.
  void fill_inner(Slot slot, int axis, float split) {
    segments_[slot.segment].nodes[slot.node] = KdNode::inner(axis, split, node_count_);
  }

  /// Appends a leaf with the given triangles; its node, first and count fields are set here.
  void add_leaf(KdLeaf leaf, std::span<const std::uint32_t> triangles) {
    Segment& s = open_segment();
    for (std::uint32_t t : triangles) s.indices.push_back(t);
    leaf.node = node_count_;
    leaf.first = index_count_;
    leaf.count = static_cast<std::uint32_t>(triangles.size());
    s.nodes.push_back(KdNode::leaf(leaf.first, leaf.count));
    s.leaves.push_back(leaf);
    ++node_count_;
    index_count_ += leaf.count;
  }

  /// Moves everything `other` holds after what this writer holds.
  void splice(SubtreeWriter&& other) {
    for (Segment& s : other.segments_) {
      s.node_start += node_count_;
      s.index_start += index_count_;
      segments_.push_back(std::move(s));
    }
    node_count_ += other.node_count_;
    index_count_ += other.index_count_;
    open_ = false;  // later nodes start a segment whose references are relative to this writer
  }

  /// Copies the nodes, leaves and indices out, with every reference made absolute, and
  /// fills `leaf_of_node` (leaf id of each leaf node, kNoHit for inner nodes).
  void write_to(std::vector<KdNode>& nodes, std::vector<KdLeaf>& leaves, std::vector<std::uint32_t>& indices,
                std::vector<std::uint32_t>& leaf_of_node) const {
    std::vector<std::size_t> leaf_start(segments_.size() + 1, 0);
    for (std::size_t i = 0; i < segments_.size(); ++i) leaf_start[i + 1] = leaf_start[i] + segments_[i].leaves.size();
    // Sizing value-initialises (and faults in) 57 MB on kitchen: the four arrays in parallel.
    tbb::parallel_invoke([&] { resize_on_huge_pages(nodes, node_count_); },
                         [&] { resize_on_huge_pages(indices, index_count_); },
                         [&] { resize_on_huge_pages(leaves, leaf_start.back()); },
                         [&] { resize_on_huge_pages(leaf_of_node, node_count_); });
    // Segments fill disjoint ranges, so they are copied in parallel.
    tbb::parallel_for(std::size_t{0}, segments_.size(), [&](std::size_t i) {
      const Segment& s = segments_[i];
      // References in a segment are relative to the writer it was written in.
      const std::uint32_t node_shift = s.node_start - s.first_node, index_shift = s.index_start - s.first_index;
      // A segment's leaves are in the order of its leaf nodes.
      auto leaf_id = static_cast<std::uint32_t>(leaf_start[i]);
      for (std::size_t j = 0; j < s.nodes.size(); ++j) {
        const KdNode& n = s.nodes[j];
        const bool is_leaf = n.is_leaf();
        nodes[s.node_start + j] = is_leaf ? KdNode::leaf(n.first_triangle() + index_shift, n.triangle_count())
                                          : KdNode::inner(n.axis(), n.split(), n.above_child() + node_shift);
        leaf_of_node[s.node_start + j] = is_leaf ? leaf_id++ : kNoHit;
      }
      KdLeaf* out = leaves.data() + leaf_start[i];
      s.leaves.copy_to(out);
      for (std::size_t j = 0; j < s.leaves.size(); ++j) {
        out[j].node += node_shift;
        out[j].first += index_shift;
      }
      s.indices.copy_to(indices.data() + s.index_start);
    });
  }


 private:
  struct Segment {
    explicit Segment(ChunkPool& pool) : nodes(pool), leaves(pool), indices(pool) {}
    ChunkedArray<KdNode> nodes;
    ChunkedArray<KdLeaf> leaves;
    ChunkedArray<std::uint32_t> indices;
    // Index of the first node (first triangle index) within the writer the segment was
    // written in, and within the writer that holds it now: the difference is what its
    // references must be shifted by.
    std::uint32_t first_node = 0, first_index = 0;
    std::uint32_t node_start = 0, index_start = 0;
  };

  Segment& open_segment() {
    if (!open_) {
      Segment s(*pool_);
      s.first_node = s.node_start = node_count_;
      s.first_index = s.index_start = index_count_;
      segments_.push_back(std::move(s));
      open_ = true;
    }
    return segments_.back();
  }

  ChunkPool* pool_;
  std::vector<Segment> segments_;
  std::uint32_t node_count_ = 0, index_count_ = 0;
  bool open_ = false;
};

}  // namespace lvbrt::kdbuild
