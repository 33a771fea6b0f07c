#include "formats/h5.h"
#include "formats/h5_internal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace formats::h5 {

namespace {
// HDF5 registers an atexit() routine that closes every file still open. A file whose close
// has already failed (a full disk) stays in its table half closed, and closing it again at
// exit crashed the program (SIGSEGV in H5F__close_cb) after it had printed its message and
// chosen its exit code. Every file here is closed by its Handle before main returns (the
// command-line tools catch every exception in main), so nothing is left for that routine.
// H5dont_atexit must come before any other HDF5 call, hence a static initialiser.
const bool g_no_hdf5_atexit = [] {
  H5dont_atexit();
  return true;
}();
}  // namespace

void quiet_errors() {
  // thread_local: a thread-safe HDF5 build (Debian's) keeps this setting per thread.
  static thread_local const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

namespace {

herr_t innermost_cb(unsigned n, const H5E_error2_t* err, void* data) {
  // Walking upward, entry 0 is where the failure started: the most specific message.
  if (n == 0 && err->desc) {
    // One line: some descriptions embed ctime()'s text, which ends in a newline.
    std::string d = err->desc;
    std::replace(d.begin(), d.end(), '\n', ' ');
    *static_cast<std::string*>(data) = d;
  }
  return 0;
}

Handle access_plist() {
  Handle fapl = make_plist(H5P_FILE_ACCESS);
  // Locks protect against two writers; on file systems without flock (some NFS mounts)
  // go on without them rather than refuse to run.
  if (H5Pset_file_locking(fapl.id(), true, true) < 0) fail("", "", "cannot configure file locking");
  return fapl;
}

// Superblock versions >= 2 keep "file consistency flags" in byte 11 (HDF5 file format spec,
// section II.A); bit 2 is set while a SWMR writer has the file open and stays set when the
// writer is killed.
bool superblock_says_swmr(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char sb[12] = {};
  if (!in.read(reinterpret_cast<char*>(sb), sizeof sb)) return false;
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(sb, sig, 8) != 0) return false;
  return sb[8] >= 2 && (sb[11] & 0x04) != 0;
}

}  // namespace

std::string describe_type(hid_t t) {
  const H5T_class_t cls = H5Tget_class(t);
  const std::size_t bits = H5Tget_size(t) * 8;
  switch (cls) {
    case H5T_INTEGER:
      return std::string(H5Tget_sign(t) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
    case H5T_FLOAT: return "float" + std::to_string(bits);
    case H5T_STRING: return H5Tis_variable_str(t) > 0 ? "variable-length string" : "fixed-length string";
    case H5T_COMPOUND: return "compound";
    case H5T_ARRAY: return "array type";
    case H5T_ENUM: return "enum";
    case H5T_VLEN: return "variable-length sequence";
    default: return "HDF5 type class " + std::to_string(static_cast<int>(cls));
  }
}

std::string dims_text(const std::vector<hsize_t>& d) {
  std::string s = "(";
  for (std::size_t k = 0; k < d.size(); ++k) s += (k ? ", " : "") + std::to_string(d[k]);
  return s + ")";
}

std::string hdf5_detail() {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_cb, &detail);
  return detail;
}

void fail(const std::string& file, const std::string& object, const std::string& what) {
  std::string msg;
  if (!file.empty()) msg += file + ": ";
  if (!object.empty()) msg += object + ": ";
  msg += what;
  const std::string detail = hdf5_detail();
  if (!detail.empty()) msg += " (HDF5: " + detail + ")";
  H5Eclear2(H5E_DEFAULT);
  throw FormatError(msg);
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    m_id = o.m_id;
    m_closer = o.m_closer;
    o.m_id = H5I_INVALID_HID;
  }
  return *this;
}

bool Handle::reset() {
  bool ok = true;
  if (m_id >= 0 && m_closer) ok = m_closer(m_id) >= 0;
  m_id = H5I_INVALID_HID;
  return ok;
}

Handle make_dataspace(const std::vector<hsize_t>& dims, const std::vector<hsize_t>& max_dims) {
  quiet_errors();
  hid_t id = dims.empty() ? H5Screate(H5S_SCALAR)
                          : H5Screate_simple(static_cast<int>(dims.size()), dims.data(),
                                             max_dims.empty() ? nullptr : max_dims.data());
  if (id < 0) fail("", "", "cannot create a dataspace of shape " + dims_text(dims));
  return Handle(id, H5Sclose);
}

Handle make_plist(hid_t cls) {
  quiet_errors();
  hid_t id = H5Pcreate(cls);
  if (id < 0) fail("", "", "cannot create a property list");
  return Handle(id, H5Pclose);
}

hid_t file_type(DType t) {
  switch (t) {
    case DType::kInt64: return H5T_STD_I64LE;
    case DType::kInt32: return H5T_STD_I32LE;
    case DType::kUInt8: return H5T_STD_U8LE;
    case DType::kFloat64: return H5T_IEEE_F64LE;
  }
  return H5I_INVALID_HID;
}

hid_t memory_type(DType t) {
  switch (t) {
    case DType::kInt64: return H5T_NATIVE_INT64;
    case DType::kInt32: return H5T_NATIVE_INT32;
    case DType::kUInt8: return H5T_NATIVE_UINT8;
    case DType::kFloat64: return H5T_NATIVE_DOUBLE;
  }
  return H5I_INVALID_HID;
}

// ---------------------------------------------------------------------------------------
// File

File File::create(const std::string& path) {
  quiet_errors();
  Handle fapl = access_plist();
  if (H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) < 0)
    h5::fail(path, "/", "cannot request the latest file format");
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id());
  if (f < 0) h5::fail(path, "/", "cannot create file");
  return File(Handle(f, H5Fclose), path, false);
}

File File::open_read(const std::string& path) {
  quiet_errors();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) h5::fail(path, "", std::string("cannot open: ") + std::strerror(errno));
  const bool swmr = superblock_says_swmr(path);
  Handle fapl = access_plist();
  hid_t f = H5Fopen(path.c_str(), swmr ? (H5F_ACC_RDONLY | H5F_ACC_SWMR_READ) : H5F_ACC_RDONLY, fapl.id());
  // A writer holds the file's lock from its creation until it starts SWMR writing (a few
  // milliseconds): a reader that comes then waits and tries again, for up to 2 s.
  for (int attempt = 0; f < 0 && attempt < 40 && hdf5_detail().find("lock") != std::string::npos; ++attempt) {
    ::usleep(50000);
    const bool now_swmr = superblock_says_swmr(path);
    f = H5Fopen(path.c_str(), now_swmr ? (H5F_ACC_RDONLY | H5F_ACC_SWMR_READ) : H5F_ACC_RDONLY, fapl.id());
    if (f >= 0) return File(Handle(f, H5Fclose), path, now_swmr);
  }
  if (f < 0) h5::fail(path, "", "cannot open as an HDF5 file (not HDF5, truncated or damaged)");
  return File(Handle(f, H5Fclose), path, swmr);
}

File File::open_write(const std::string& path) {
  quiet_errors();
  Handle fapl = access_plist();
  // SWMR writing needs the latest-format bounds on the open, not only at creation.
  if (H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) < 0)
    h5::fail(path, "/", "cannot request the latest file format");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.id());
  if (f < 0) h5::fail(path, "", "cannot open for writing");
  return File(Handle(f, H5Fclose), path, false);
}

void File::start_swmr_write() {
  if (H5Fstart_swmr_write(id()) < 0) fail("cannot start SWMR writing");
}

void File::flush() {
  if (H5Fflush(id(), H5F_SCOPE_GLOBAL) < 0) fail("cannot flush");
  Handle fapl(H5Fget_access_plist(id()), H5Pclose);
  if (fapl.valid() && H5Pget_driver(fapl.id()) == H5FD_SEC2) {
    void* handle = nullptr;
    if (H5Fget_vfd_handle(id(), H5P_DEFAULT, &handle) >= 0 && handle) {
      if (::fsync(*static_cast<int*>(handle)) != 0) fail(std::string("fsync failed: ") + std::strerror(errno));
    }
  }
}

void sync_path(const std::string& path, const std::string& what) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw FormatError(path + ": cannot open to sync " + what + ": " + std::strerror(errno));
  const int r = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (r != 0) throw FormatError(path + ": fsync of " + what + " failed: " + std::strerror(err));
}

}  // namespace formats::h5
