// An output file that appears complete or not at all: written to a temporary file beside
// the target, then renamed over it by commit(). Dropped without commit(), it removes the
// temporary file and leaves any old file intact.
//
//   AtomicFile out("mesh.ply");             // throws MeshError when the folder is not writable
//   out.stream() << ...;
//   out.commit();                           // flush, fsync, rename; throws MeshError
#pragma once
#include <fstream>
#include <string>

namespace hfx::mesh {

class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  void commit();

 private:
  std::string path_, target_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace hfx::mesh
