#pragma once
// Per-voxel values over a grid's linear index, stored sparsely: pages of kPageSize consecutive
// indices (a run along one x row) allocated on the first write of a value other than the fill,
// under a directory of leaves (a few pages' pointers) and chunks (leaves' pointers) allocated
// the same way. Memory grows with the space written, not the
// bounds; an unwritten voxel reads as the fill. Keyed by the grid's own index, so code that walks
// the grid in index order, or steps indices by strides, sees the same voxels in the same order as
// over a dense array.
//
// Thread safety: Get and concurrent Ref or Set of distinct voxels from several threads are safe
// (pages are published with compare-and-swap); Clear, copying and assignment are not.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>

namespace eaae {

template <typename T>
class VoxelPages {
 public:
  static constexpr int kPageBits = 6;  ///< 64 voxels a page: 6.4 m of a row at 0.1 m
  /// Pages per directory leaf (log2): a leaf of 16 page pointers (128 B) spans 1024 voxels,
  /// half a row of a 200 m grid at 0.1 m. A row's known voxels are a few runs, so a leaf per few
  /// pages: a level of 256 page pointers (8 rows) was a ninth full on the site.
  static constexpr int kLeafBits = 4;
  /// Leaves per chunk (log2): 64 leaf pointers (512 B), 65 536 voxels.
  static constexpr int kChunkBits = 6;
  static constexpr std::int64_t kPageSize = std::int64_t{1} << kPageBits;

  VoxelPages() = default;
  /// `size` voxels (indices 0 to size - 1), each reading `fill` until written.
  VoxelPages(std::int64_t size, T fill) : size_(size), fill_(fill) {
    chunks_ = static_cast<size_t>((size + kChunkVoxels - 1) / kChunkVoxels);
    top_ = std::make_unique<std::atomic<Chunk*>[]>(chunks_);
    for (size_t c = 0; c < chunks_; ++c) top_[c].store(nullptr, std::memory_order_relaxed);
  }
  VoxelPages(const VoxelPages& other) : VoxelPages(other.size_, other.fill_) { CopyFrom(other); }
  VoxelPages& operator=(const VoxelPages& other) {
    if (this != &other) {
      VoxelPages copy(other);
      Swap(copy);
    }
    return *this;
  }
  VoxelPages(VoxelPages&& other) noexcept { Swap(other); }
  VoxelPages& operator=(VoxelPages&& other) noexcept {
    if (this != &other) {
      VoxelPages moved(std::move(other));
      Swap(moved);
    }
    return *this;
  }
  ~VoxelPages() { Release(); }

  std::int64_t size() const { return size_; }
  const T& fill() const { return fill_; }

  /// The value of voxel i (the fill when its page was never written).
  T Get(std::int64_t i) const {
    const T* p = FindPage(i);
    return p == nullptr ? fill_ : p[i & kPageMask];
  }
  /// A reference to voxel i's value, allocating its page.
  T& Ref(std::int64_t i) { return PageOf(i)[i & kPageMask]; }
  /// The values of voxel i's page (its first voxel is i & ~(kPageSize - 1)), allocating it: for
  /// loops over runs of voxels, one lookup a page.
  T* Page(std::int64_t i) { return PageOf(i); }
  /// The same without allocating: null when the page holds only the fill.
  const T* FindPage(std::int64_t i) const {
    const Chunk* c = top_[static_cast<size_t>(i >> kChunkShift)].load(std::memory_order_acquire);
    if (c == nullptr) return nullptr;
    const Leaf* l = c->leaves[static_cast<size_t>((i >> kLeafShift) & kChunkMask)].load(
        std::memory_order_acquire);
    if (l == nullptr) return nullptr;
    return l->pages[static_cast<size_t>((i >> kPageBits) & kLeafMask)].load(
        std::memory_order_acquire);
  }
  /// Copies voxels first..first + count - 1 into out.
  void Read(std::int64_t first, std::int64_t count, T* out) const {
    while (count > 0) {
      const std::int64_t run = std::min(count, kPageSize - (first & kPageMask));
      const T* p = FindPage(first);
      if (p == nullptr) {
        std::fill(out, out + run, fill_);
      } else {
        std::copy(p + (first & kPageMask), p + (first & kPageMask) + run, out);
      }
      first += run, count -= run, out += run;
    }
  }
  /// Writes values into voxels first..first + count - 1; a run of fills within a page never
  /// written allocates nothing.
  void Write(std::int64_t first, std::int64_t count, const T* values) {
    while (count > 0) {
      const std::int64_t run = std::min(count, kPageSize - (first & kPageMask));
      if (FindPage(first) != nullptr || !AllFill(values, run)) {
        std::copy(values, values + run, PageOf(first) + (first & kPageMask));
      }
      first += run, count -= run, values += run;
    }
  }
  /// Writes voxel i; writing the fill to an unallocated page allocates nothing.
  void Set(std::int64_t i, const T& value) {
    if (Same(value, fill_) && !Allocated(i)) return;
    Ref(i) = value;
  }
  /// Voxel i's page exists.
  bool Allocated(std::int64_t i) const { return FindPage(i) != nullptr; }
  /// Every voxel back to the fill; the pages are freed.
  void Clear() {
    Release();
    for (size_t c = 0; c < chunks_; ++c) top_[c].store(nullptr, std::memory_order_relaxed);
  }
  /// Calls f(first_index, values, count) for each allocated page in index order; `count` is
  /// kPageSize except for a last page cut by the size.
  template <typename F>
  void ForEachPage(F&& f) const {
    for (size_t c = 0; c < chunks_; ++c) {
      const Chunk* chunk = top_[c].load(std::memory_order_acquire);
      if (chunk == nullptr) continue;
      for (size_t j = 0; j < kChunkLeaves; ++j) {
        const Leaf* leaf = chunk->leaves[j].load(std::memory_order_acquire);
        if (leaf == nullptr) continue;
        for (size_t k = 0; k < kLeafPages; ++k) {
          const T* p = leaf->pages[k].load(std::memory_order_acquire);
          if (p == nullptr) continue;
          const std::int64_t first = static_cast<std::int64_t>(c) * kChunkVoxels +
                                     static_cast<std::int64_t>(j) * kLeafVoxels +
                                     static_cast<std::int64_t>(k) * kPageSize;
          f(first, p, static_cast<int>(std::min(kPageSize, size_ - first)));
        }
      }
    }
  }
  /// The same with the values writable.
  template <typename F>
  void ForEachPageMutable(F&& f) {
    ForEachPage([&](std::int64_t first, const T* values, int count) {
      f(first, const_cast<T*>(values), count);
    });
  }
  /// Pages allocated, and the bytes the store holds in all (pages, leaves, chunks and the top).
  std::int64_t pages() const { return pages_.load(std::memory_order_relaxed); }
  std::int64_t bytes() const {
    return pages() * kPageSize * static_cast<std::int64_t>(sizeof(T)) +
           leaf_count_.load(std::memory_order_relaxed) * static_cast<std::int64_t>(sizeof(Leaf)) +
           chunk_count_.load(std::memory_order_relaxed) * static_cast<std::int64_t>(sizeof(Chunk)) +
           static_cast<std::int64_t>(chunks_ * sizeof(std::atomic<Chunk*>));
  }

 private:
  static constexpr int kLeafShift = kPageBits + kLeafBits;
  static constexpr int kChunkShift = kLeafShift + kChunkBits;
  static constexpr std::int64_t kLeafVoxels = std::int64_t{1} << kLeafShift;
  static constexpr std::int64_t kChunkVoxels = std::int64_t{1} << kChunkShift;
  static constexpr size_t kLeafPages = size_t{1} << kLeafBits;
  static constexpr size_t kChunkLeaves = size_t{1} << kChunkBits;
  static constexpr std::int64_t kPageMask = kPageSize - 1;
  static constexpr std::int64_t kLeafMask = static_cast<std::int64_t>(kLeafPages) - 1;
  static constexpr std::int64_t kChunkMask = static_cast<std::int64_t>(kChunkLeaves) - 1;
  struct Leaf {
    Leaf() {
      for (auto& p : pages) p.store(nullptr, std::memory_order_relaxed);
    }
    std::atomic<T*> pages[kLeafPages];
  };
  struct Chunk {
    Chunk() {
      for (auto& l : leaves) l.store(nullptr, std::memory_order_relaxed);
    }
    std::atomic<Leaf*> leaves[kChunkLeaves];
  };
  // The pointer in `slot`, allocating (and counting) a fresh N when it is null: another thread
  // may publish one first, which is then taken.
  template <typename N>
  static N* Publish(std::atomic<N*>& slot, std::atomic<std::int64_t>& count) {
    N* n = slot.load(std::memory_order_acquire);
    if (n != nullptr) return n;
    auto fresh = std::make_unique<N>();
    if (slot.compare_exchange_strong(n, fresh.get(), std::memory_order_acq_rel)) {
      n = fresh.release();
      count.fetch_add(1, std::memory_order_relaxed);
    }
    return n;
  }
  static bool Same(const T& a, const T& b) {
    if constexpr (std::is_floating_point_v<T>) return a == b || (a != a && b != b);  // NaN fills
    return a == b;
  }
  bool AllFill(const T* values, std::int64_t n) const {
    bool all = true;
    for (std::int64_t k = 0; k < n; ++k) all = all && Same(values[k], fill_);
    return all;
  }
  T* PageOf(std::int64_t i) {
    Chunk* c = Publish(top_[static_cast<size_t>(i >> kChunkShift)], chunk_count_);
    Leaf* l = Publish(c->leaves[static_cast<size_t>((i >> kLeafShift) & kChunkMask)], leaf_count_);
    std::atomic<T*>& page = l->pages[static_cast<size_t>((i >> kPageBits) & kLeafMask)];
    T* p = page.load(std::memory_order_acquire);
    if (p == nullptr) {
      std::unique_ptr<T[]> fresh(new T[kPageSize]);
      std::fill(fresh.get(), fresh.get() + kPageSize, fill_);
      if (page.compare_exchange_strong(p, fresh.get(), std::memory_order_acq_rel)) {
        p = fresh.release();
        pages_.fetch_add(1, std::memory_order_relaxed);
      }
    }
    return p;
  }
  void CopyFrom(const VoxelPages& other) {
    other.ForEachPage([&](std::int64_t first, const T* values, int count) {
      std::copy(values, values + count, PageOf(first));
    });
  }
  void Release() {
    for (size_t c = 0; c < chunks_; ++c) {
      Chunk* chunk = top_[c].load(std::memory_order_relaxed);
      if (chunk == nullptr) continue;
      for (auto& l : chunk->leaves) {
        Leaf* leaf = l.load(std::memory_order_relaxed);
        if (leaf == nullptr) continue;
        for (auto& p : leaf->pages) delete[] p.load(std::memory_order_relaxed);
        delete leaf;
      }
      delete chunk;
    }
    pages_.store(0, std::memory_order_relaxed);
    leaf_count_.store(0, std::memory_order_relaxed);
    chunk_count_.store(0, std::memory_order_relaxed);
  }
  void Swap(VoxelPages& other) noexcept {
    std::swap(size_, other.size_);
    std::swap(fill_, other.fill_);
    std::swap(chunks_, other.chunks_);
    std::swap(top_, other.top_);
    const std::int64_t p = pages_.load(), q = other.pages_.load();
    pages_.store(q);
    other.pages_.store(p);
    const std::int64_t c = chunk_count_.load(), d = other.chunk_count_.load();
    chunk_count_.store(d);
    other.chunk_count_.store(c);
    const std::int64_t l = leaf_count_.load(), m = other.leaf_count_.load();
    leaf_count_.store(m);
    other.leaf_count_.store(l);
  }

  std::int64_t size_{0};
  T fill_{};
  size_t chunks_{0};
  std::unique_ptr<std::atomic<Chunk*>[]> top_;
  std::atomic<std::int64_t> pages_{0};
  std::atomic<std::int64_t> leaf_count_{0};
  std::atomic<std::int64_t> chunk_count_{0};
};

}  // namespace eaae
