// An output file that appears complete or not at all: written to a temporary file beside the
// target (same folder, so the rename is atomic), then renamed over it by commit(). Dropped
// without commit() — an error, an exception — it removes the temporary file and leaves any
// old file as it was. A symbolic link as the target is followed (the link survives); a
// target that exists and is not a regular file (a folder, /dev/null) is refused.
//
//   hfx::AtomicFile out("bake.vdb");       // throws hfx::FileError (folder not writable, ...)
//   out.stream() << text;                  // or let a library write to out.temp_path()
//   out.commit();                          // flush, fsync, rename; throws hfx::FileError
//
//   hfx::write_file_atomic("model.inc", text);  // the same for bytes in memory
#pragma once
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hfx {

// What went wrong, naming the file: "cannot write 'out/a.png': Permission denied".
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return tmp_; }
  std::ofstream& stream();  // the temporary file, opened for binary writing on first use
  void commit();

 private:
  std::string path_, target_, tmp_;
  std::ofstream out_;
  bool opened_ = false, committed_ = false;
};

void write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace hfx
