// .vdb files through AtomicFile (vdb_file.h).
#include "vdb_file.h"

#include <openvdb/io/Archive.h>
#include <openvdb/io/File.h>

#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <sys/stat.h>

#include <sstream>
#include <vector>

#include "hfx/atomic_file.h"
#include "hfx/vdb/bake.h"
#include "hfx/vdb/job.h"

namespace hfx::vdb {
namespace {

// io::File's writer on a stream of ours: Archive::write with the seekable layout is what
// io::File::write calls on its own std::ofstream.
class StreamArchive : public openvdb::io::Archive {
 public:
  void write_to(std::ostream& os, const openvdb::GridCPtrVec& grids, const openvdb::MetaMap& meta) const {
    Archive::write(os, grids, /*seekable=*/true, meta);
  }
};

// A shallow copy of a grid whose leaf buffers are compressed on all the arena's threads.
// Grid::writeBuffers writes the leaves one after another, each compressed on the calling
// thread (most of a bake's write). Here runs of consecutive leaves are written, each into
// a buffer of its own that carries the file stream's settings (compression, background,
// stream metadata: copyfmt copies them), and the buffers go to the file in tree order:
// the same bytes, since a leaf's bytes depend only on the leaf and those settings.
template <class GridT>
class ParallelBuffersGrid final : public GridT {
 public:
  using TreePtr = typename GridT::TreePtrType;
  using XformPtr = openvdb::math::Transform::Ptr;
  // Shares the tree and the transform (a copied Transform is simplified through a matrix,
  // which can change its last bits) and copies the metadata, as Grid's shallow copies do.
  ParallelBuffersGrid(TreePtr tree, const openvdb::MetaMap& meta, XformPtr xform) : GridT(tree) {
    static_cast<openvdb::MetaMap&>(*this) = meta;
    this->setTransform(xform);
  }
  explicit ParallelBuffersGrid(const GridT& grid) : ParallelBuffersGrid(tree_of(grid), grid, xform_of(grid)) {}

  // Archive::write works on a copy of each grid (to add its metadata): the copy keeps this
  // writer.
  openvdb::GridBase::Ptr copyGrid() override { return with(*this, xform_of(*this)); }
  openvdb::GridBase::ConstPtr copyGrid() const override { return with(*this, xform_of(*this)); }
  openvdb::GridBase::ConstPtr copyGridReplacingMetadata(const openvdb::MetaMap& meta) const override {
    return with(meta, xform_of(*this));
  }
  openvdb::GridBase::ConstPtr copyGridReplacingTransform(XformPtr xform) const override { return with(*this, xform); }
  openvdb::GridBase::ConstPtr copyGridReplacingMetadataAndTransform(const openvdb::MetaMap& meta,
                                                                   XformPtr xform) const override {
    return with(meta, xform);
  }

  void writeBuffers(std::ostream& os) const override {
    using LeafT = typename GridT::TreeType::LeafNodeType;
    if (this->hasMultiPassIO()) return GridT::writeBuffers(os);
    // The leaves in the order RootNode/InternalNode::writeBuffers visit them.
    std::vector<const LeafT*> leaves;
    leaves.reserve(this->tree().leafCount());
    for (auto l2 = this->tree().root().cbeginChildOn(); l2; ++l2)
      for (auto l1 = l2->cbeginChildOn(); l1; ++l1)
        for (auto leaf = l1->cbeginChildOn(); leaf; ++leaf) leaves.push_back(&*leaf);
    const bool half = this->saveFloatAsHalf();
    constexpr size_t kRun = 64;  // leaves per buffer (≈ 100 KB of a level set's values)
    // The file stream's settings, copied once: the tasks read this copy, not the stream the
    // last stage is writing to.
    std::ostringstream settings;
    settings.copyfmt(os);
    size_t next = 0;
    tbb::parallel_pipeline(
        2 * static_cast<size_t>(tbb::this_task_arena::max_concurrency()),
        tbb::make_filter<void, size_t>(tbb::filter_mode::serial_in_order,
                                       [&](tbb::flow_control& fc) -> size_t {
                                         if (next >= leaves.size()) fc.stop();
                                         const size_t first = next;
                                         next += kRun;
                                         return first;
                                       }) &
            tbb::make_filter<size_t, std::string>(tbb::filter_mode::parallel,
                                                  [&](size_t first) {
                                                    std::ostringstream run;
                                                    run.copyfmt(settings);
                                                    const size_t end = std::min(first + kRun, leaves.size());
                                                    for (size_t i = first; i < end; ++i) leaves[i]->writeBuffers(run, half);
                                                    return std::move(run).str();
                                                  }) &
            tbb::make_filter<std::string, void>(tbb::filter_mode::serial_in_order, [&](const std::string& bytes) {
              os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
            }));
  }

 private:
  static TreePtr tree_of(const GridT& g) { return openvdb::ConstPtrCast<typename GridT::TreeType>(g.constTreePtr()); }
  static XformPtr xform_of(const GridT& g) { return openvdb::ConstPtrCast<openvdb::math::Transform>(g.constTransformPtr()); }
  std::shared_ptr<ParallelBuffersGrid> with(const openvdb::MetaMap& meta, XformPtr xform) const {
    return std::make_shared<ParallelBuffersGrid>(tree_of(*this), meta, xform);
  }
};

// The grids with their leaf buffers written in parallel (types Archive writes in one pass).
openvdb::GridCPtrVec parallel_writers(const openvdb::GridCPtrVec& grids) {
  openvdb::GridCPtrVec out;
  for (const auto& g : grids) {
    openvdb::GridBase::ConstPtr w = g;
    g->apply<openvdb::TypeList<openvdb::FloatGrid, openvdb::DoubleGrid, openvdb::Vec3SGrid, openvdb::Int32Grid>>(
        [&](const auto& typed) {
          using GridT = std::decay_t<decltype(typed)>;
          w = std::make_shared<ParallelBuffersGrid<GridT>>(typed);
        });
    out.push_back(w);
  }
  return out;
}

}  // namespace

uint64_t estimated_file_bytes(const openvdb::GridCPtrVec& grids) {
  constexpr uint64_t kMaskBytes = 64, kNodeBytes = 1024;
  uint64_t bytes = 4096;  // header, descriptors, file metadata
  for (const auto& g : grids) {
    const uint64_t value_bytes = g->isType<openvdb::Vec3SGrid>() ? 12 : g->isType<openvdb::DoubleGrid>() ? 8 : 4;
    // What io::File's mask compression keeps: each leaf's mask and its active values (zip
    // then typically writes 60-70% of that; halves are counted as floats).
    bytes += g->baseTree().leafCount() * (kMaskBytes + 1) + g->baseTree().activeLeafVoxelCount() * value_bytes;
    bytes += g->baseTree().nonLeafCount() * kNodeBytes + 1024;  // nodes above, the grid's metadata
  }
  return bytes;
}

void write_vdb_file(const std::string& path, const openvdb::GridCPtrVec& grids, const openvdb::MetaMap& meta,
                    const Progress& progress, bool space_check) {
  if (space_check)
    check_free_space(path, estimated_file_bytes(grids),
                     "the grids' active values uncompressed; --no-space-check writes anyway, and a full disk is still an error");
  AtomicFile out(path);
  out.cancel_on(progress.cancel);
  try {
    StreamArchive().write_to(out.stream(), parallel_writers(grids), meta);
  } catch (const openvdb::Exception& e) {
    // A failed write shows first as the stream's error (commit names it); else OpenVDB's.
    if (out.cancelled()) throw Cancelled();
    const std::string why = out.failure();
    throw FileError(why.empty() ? "cannot write '" + path + "': " + e.what() : why);
  }
  progress.check();
  out.commit();
}

std::string file_bake_id(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return "";
  openvdb::initialize();
  try {
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);  // reads the header and every grid's descriptor
    openvdb::MetaMap::Ptr meta = file.getMetadata();
    file.close();
    auto id = meta ? meta->getMetadata<openvdb::StringMetadata>("hfx_bake_id") : nullptr;
    return id ? id->value() : "";
  } catch (const std::exception&) {
    return "";  // not a .vdb (or a damaged one): bake it again
  }
}

}  // namespace hfx::vdb
