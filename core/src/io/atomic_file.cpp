#include "hfx/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace hfx {

namespace {

std::string reason() { return std::strerror(errno); }

std::string folder_of(const std::string& path) {
  size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path), target_(path) {
  struct stat st;
  if (lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    if (char* real = realpath(path.c_str(), nullptr)) {
      target_ = real;
      std::free(real);
    }
  }
  // Only a regular file may be replaced: a rename over /dev/null would replace the device.
  if (stat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw FileError("cannot write '" + path + "': it exists and is not a regular file; choose another output name");
  tmp_ = target_ + ".tmp.XXXXXX";
  int fd = mkstemp(tmp_.data());
  if (fd < 0)
    throw FileError("cannot write '" + path + "': " + reason() + " (is the folder '" + folder_of(target_) +
                    "' there and writable?)");
  // mkstemp makes the file private (0600); give it the permissions of any new file.
  mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  close(fd);
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (opened_) out_.close();
  unlink(tmp_.c_str());
}

std::ofstream& AtomicFile::stream() {
  if (!opened_) {
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw FileError("cannot write '" + path_ + "': " + reason());
    opened_ = true;
  }
  return out_;
}

void AtomicFile::commit() {
  if (opened_) {
    out_.flush();
    bool ok = out_.good();
    out_.close();
    if (!ok || out_.fail()) throw FileError("cannot write '" + path_ + "': " + reason() + " (disk full?)");
  }
  // fsync before the rename, so that a crash cannot leave a renamed but empty file.
  int fd = open(tmp_.c_str(), O_RDONLY);
  if (fd < 0 || fsync(fd) != 0) {
    std::string why = reason();
    if (fd >= 0) close(fd);
    throw FileError("cannot write '" + path_ + "': " + why);
  }
  close(fd);
  if (std::rename(tmp_.c_str(), target_.c_str()) != 0)
    throw FileError("cannot replace '" + path_ + "' with the new file: " + reason());
  committed_ = true;
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
  AtomicFile file(path);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.commit();
}

}  // namespace hfx
