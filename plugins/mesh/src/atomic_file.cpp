#include "atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hfx/mesh/mesh_io.h"

namespace hfx::mesh {

AtomicFile::AtomicFile(const std::string& path) : path_(path), target_(path) {
  // Only a regular file may be replaced (a rename over /dev/null would replace the device);
  // a symbolic link is followed so that the link survives.
  struct stat st;
  if (lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    if (char* real = realpath(path.c_str(), nullptr)) {
      target_ = real;
      std::free(real);
    }
  }
  if (stat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw MeshError("'" + path + "' exists and is not a regular file; choose another output name");
  tmp_ = target_ + ".tmp.XXXXXX";
  int fd = mkstemp(tmp_.data());
  if (fd < 0) throw MeshError("cannot create a file beside '" + path + "': " + std::strerror(errno));
  // mkstemp makes the file private (0600); give it the usual permissions.
  mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  close(fd);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    unlink(tmp_.c_str());
    throw MeshError("cannot write '" + tmp_ + "': " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    unlink(tmp_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  bool ok = out_.good();
  out_.close();
  ok = ok && !out_.fail();
  if (ok) {
    // fsync before the rename, so that a crash cannot leave a renamed but empty file.
    int fd = open(tmp_.c_str(), O_RDONLY);
    ok = fd >= 0 && fsync(fd) == 0;
    if (fd >= 0) close(fd);
  }
  if (!ok) throw MeshError("cannot write '" + path_ + "': " + std::strerror(errno ? errno : EIO));
  if (std::rename(tmp_.c_str(), target_.c_str()) != 0)
    throw MeshError("cannot rename the new file to '" + path_ + "': " + std::strerror(errno));
  committed_ = true;
}

}  // namespace hfx::mesh
