#include "src/io/snapshot.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include "src/io/run_directory.hpp"

namespace ignis::io {
namespace {

// An HDF5 identifier closed when it goes out of scope (also when a write throws), and whose
// close can be checked where it matters (the file's).
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  bool close() {
    const herr_t s = close_(id_);
    id_ = -1;
    return s >= 0;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void write_dataset(hid_t file, hid_t dcpl, const std::string& name, hid_t type, const void* data,
                   std::size_t rows, std::size_t cols, const std::string& path) {
  const hsize_t dims[2] = {rows, cols};
  Handle space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
  Handle set(H5Dcreate2(file, name.c_str(), type, space.get(), H5P_DEFAULT, dcpl, H5P_DEFAULT),
             H5Dclose);
  if (!space.valid() || !set.valid()) throw OutputError("cannot create the dataset " + name + " in " + path);
  if (H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw OutputError("cannot write the dataset " + name + " to " + path);
  if (!set.close()) throw OutputError("cannot write the dataset " + name + " to " + path);
}

// HDF5's own report of a failure goes to stderr as a stack of internals; ignis says what
// failed in its message instead.
void silence_hdf5() {
  static const bool done = [] { return H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0; }();
  (void)done;
}

void write_time(hid_t file, double time, const std::string& path) {
  const hsize_t one = 1;
  Handle aspace(H5Screate_simple(1, &one, nullptr), H5Sclose);
  Handle attr(H5Acreate2(file, "time", H5T_NATIVE_DOUBLE, aspace.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &time) < 0)
    throw OutputError("cannot write the time attribute to " + path);
}

void write_file(const std::string& path, const SnapshotData& s) {
  silence_hdf5();
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw OutputError("cannot create " + path);
  // No modification times in the objects: the same state gives the same bytes (a restart
  // is compared with the uninterrupted run file by file).
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!dcpl.valid() || H5Pset_obj_track_times(dcpl.get(), false) < 0)
    throw OutputError("HDF5: cannot set the dataset properties for " + path);
  write_time(file.get(), s.time, path);
  for (const auto& [field, values] : s.vectors)
    write_dataset(file.get(), dcpl.get(), field, H5T_NATIVE_DOUBLE, values.data(), s.n, 3, path);
  for (const auto& [field, values] : s.labels)
    write_dataset(file.get(), dcpl.get(), field, H5T_NATIVE_INT64, values.data(), s.rows(), 1, path);
  for (const auto& [field, values] : s.scalars)
    write_dataset(file.get(), dcpl.get(), field, H5T_NATIVE_DOUBLE, values.data(), s.rows(), 1, path);
  if (s.topology.empty()) {
    // The point topology's connectivity (0, 1, ..., n-1): meshio's XDMF reader needs it listed.
    std::vector<std::int64_t> vertices(s.n);
    std::iota(vertices.begin(), vertices.end(), std::int64_t{0});
    write_dataset(file.get(), dcpl.get(), "connectivity", H5T_NATIVE_INT64, vertices.data(), s.n, 1, path);
  } else {
    write_dataset(file.get(), dcpl.get(), "connectivity", H5T_NATIVE_INT64, s.connectivity.data(), s.cells,
                  static_cast<std::size_t>(s.nodes_per_cell), path);
  }
  if (H5Fflush(file.get(), H5F_SCOPE_LOCAL) < 0 || !file.close())
    throw OutputError("cannot write " + path + " (close): the disk may be full");
}

// --- Several ranks, one file -------------------------------------------------------------

// The rank and size of comm. MPI_COMM_SELF asks nothing of MPI: a serial run never starts it.
std::pair<int, int> rank_and_size(MPI_Comm comm) {
  if (comm == MPI_COMM_SELF) return {0, 1};
  int ready = 0, done = 0;
  MPI_Initialized(&ready);
  MPI_Finalized(&done);
  if (!ready || done)
    throw std::logic_error(
        "SnapshotSeries: a communicator other than MPI_COMM_SELF needs MPI running");
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  return {rank, size};
}

// Every rank learns whether any failed and, if one did, throws the same OutputError: the
// message of the lowest failing rank. Also a barrier: no rank passes before all reached it.
void agree(MPI_Comm comm, const std::string& error) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  int first = error.empty() ? size : rank;
  MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size) return;
  std::uint64_t length = error.size();
  MPI_Bcast(&length, 1, MPI_UINT64_T, first, comm);
  std::string message = rank == first ? error : std::string(length, '\0');
  MPI_Bcast(message.data(), static_cast<int>(length), MPI_CHAR, first, comm);
  throw OutputError(first == 0 ? message : fmt::format("{} (on rank {})", message, first));
}

// One step of a collective write, its outcome agreed: the ranks give up together, so none
// is left waiting in a collective call the others have abandoned, and their handles close
// in the same order as the exception unwinds them.
template <class Step>
void together(MPI_Comm comm, Step&& step) {
  std::string error;
  try {
    step();
  } catch (const std::exception& e) {  // bad_alloc too: a rank that threw alone would hang the rest
    error = *e.what() ? e.what() : "an unnamed error";
  }
  agree(comm, error);
}

// The time and fields of a snapshot as one number, for the ranks to compare (the same build
// on every rank hashes alike). fmt's shortest form of a double tells every two apart.
std::uint64_t signature(const SnapshotData& s) {
  std::string sig = fmt::format("{}|{}|{}|{}", s.time, s.topology, s.cells, s.nodes_per_cell);
  for (const auto& f : s.vectors) sig += "|v:" + f.first;
  for (const auto& f : s.labels) sig += "|l:" + f.first;
  for (const auto& f : s.scalars) sig += "|s:" + f.first;
  return std::hash<std::string>{}(sig);
}

bool rows_fit(const SnapshotData& s) {
  for (const auto& f : s.vectors)
    if (f.second.size() != 3 * s.n) return false;
  for (const auto& f : s.labels)
    if (f.second.size() != s.rows()) return false;
  for (const auto& f : s.scalars)
    if (f.second.size() != s.rows()) return false;
  return true;
}

// A misuse (ranks that disagree on what a snapshot holds, arrays short of their rows) is
// found on every rank: one reduction gives the largest signature, the smallest (as the
// complement of the largest complement) and whether any rank's arrays miss rows.
void check_same_fields(const SnapshotData& s, MPI_Comm comm) {
  const std::uint64_t h = signature(s);
  std::uint64_t v[3] = {h, ~h, rows_fit(s) ? 0u : 1u};
  MPI_Allreduce(MPI_IN_PLACE, v, 3, MPI_UINT64_T, MPI_MAX, comm);
  if (v[0] != ~v[1])
    throw std::logic_error(
        "SnapshotSeries::write: the ranks passed different times or fields (every rank passes "
        "the same names in the same order)");
  if (v[2] != 0)
    throw std::logic_error(
        "SnapshotSeries::write: a rank's field lacks rows (n, or n x 3 for a vector)");
}

// This rank's rows of a dataset the ranks write together: [offset, offset + local) of total,
// the ranks' rows in rank order.
struct Rows {
  hsize_t offset = 0, local = 0, total = 0;
};

Rows rows_of(std::uint64_t n, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::uint64_t offset = 0, total = 0;
  MPI_Exscan(&n, &offset, 1, MPI_UINT64_T, MPI_SUM, comm);
  if (rank == 0) offset = 0;  // Exscan leaves rank 0's undefined
  MPI_Allreduce(&n, &total, 1, MPI_UINT64_T, MPI_SUM, comm);
  return {offset, n, total};
}

// write_dataset's collective form: the dataset has every rank's rows, this rank writes its own.
void write_rows(hid_t file, hid_t dcpl, hid_t dxpl, const std::string& name, hid_t type,
                const void* data, const Rows& r, std::size_t cols, const std::string& path) {
  const int rank = cols == 1 ? 1 : 2;
  const hsize_t dims[2] = {r.total, cols}, start[2] = {r.offset, 0}, count[2] = {r.local, cols};
  Handle fspace(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  Handle mspace(H5Screate_simple(rank, count, nullptr), H5Sclose);
  Handle set(H5Dcreate2(file, name.c_str(), type, fspace.get(), H5P_DEFAULT, dcpl, H5P_DEFAULT),
             H5Dclose);
  if (!fspace.valid() || !mspace.valid() || !set.valid())
    throw OutputError("cannot create the dataset " + name + " in " + path);
  // A rank without rows still takes part in the collective write, selecting nothing.
  const bool selected =
      r.local == 0
          ? H5Sselect_none(fspace.get()) >= 0 && H5Sselect_none(mspace.get()) >= 0
          : H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) >= 0;
  static const double nothing = 0;  // HDF5 refuses a null buffer even for no rows
  if (!selected ||
      H5Dwrite(set.get(), type, mspace.get(), fspace.get(), dxpl, data ? data : &nothing) < 0)
    throw OutputError("cannot write the dataset " + name + " to " + path);
  if (!set.close()) throw OutputError("cannot write the dataset " + name + " to " + path);
}

// write_file's collective form, for points: every rank calls it with its own rows, and the
// ranks agree on each step's outcome before the next.
void write_file_collective(const std::string& path, const SnapshotData& s, const Rows& r,
                           MPI_Comm comm) {
  silence_hdf5();
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  Handle dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  together(comm, [&] {
    // No modification times (reproducible files, as the serial writer's); no fill values:
    // parallel HDF5 allocates a dataset when it is created and would write it twice.
    if (!fapl.valid() || H5Pset_fapl_mpio(fapl.get(), comm, MPI_INFO_NULL) < 0 ||
        !dcpl.valid() || H5Pset_obj_track_times(dcpl.get(), false) < 0 ||
        H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER) < 0 || !dxpl.valid() ||
        H5Pset_dxpl_mpio(dxpl.get(), H5FD_MPIO_COLLECTIVE) < 0)
      throw OutputError("HDF5: cannot set the parallel file and dataset properties for " + path);
  });
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  together(comm, [&] {
    if (!file.valid()) throw OutputError("cannot create " + path);
  });
  together(comm, [&] { write_time(file.get(), s.time, path); });
  const auto write = [&](const std::string& name, hid_t type, const void* data, std::size_t cols) {
    together(comm, [&] { write_rows(file.get(), dcpl.get(), dxpl.get(), name, type, data, r, cols, path); });
  };
  for (const auto& [field, values] : s.vectors) write(field, H5T_NATIVE_DOUBLE, values.data(), 3);
  for (const auto& [field, values] : s.labels) write(field, H5T_NATIVE_INT64, values.data(), 1);
  for (const auto& [field, values] : s.scalars) write(field, H5T_NATIVE_DOUBLE, values.data(), 1);
  // The point topology of the whole file: this rank's points are vertices offset, offset + 1, ...
  std::vector<std::int64_t> vertices(r.local);
  std::iota(vertices.begin(), vertices.end(), static_cast<std::int64_t>(r.offset));
  write("connectivity", H5T_NATIVE_INT64, vertices.data(), 1);
  together(comm, [&] {
    if (H5Fflush(file.get(), H5F_SCOPE_LOCAL) < 0 || !file.close())
      throw OutputError("cannot write " + path + " (close): the disk may be full");
  });
}

void make_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create " + dir + ": " + ec.message());
}

// Snapshots a continued run's checkpoint does not list (written after it) are written again.
void remove_snapshots_from(const std::string& dir, std::size_t first) {
  for (std::size_t k = first;; ++k) {
    const std::string path = fmt::format("{}/{:04d}.h5", dir, k);
    if (!std::filesystem::exists(path)) break;
    std::filesystem::remove(path);
  }
}

}  // namespace

std::size_t snapshot_bytes(const SnapshotData& s) {
  return 8 * (3 * s.vectors.size() * s.n + (s.scalars.size() + s.labels.size()) * s.rows() +
              (s.topology.empty() ? s.n : s.connectivity.size()));
}

SnapshotSeries::SnapshotSeries(std::string directory, std::string name, MPI_Comm comm)
    : dir_(std::move(directory)), name_(std::move(name)), comm_(comm) {
  std::tie(rank_, size_) = rank_and_size(comm_);
  if (size_ == 1) {
    make_directory(dir_);
    return;
  }
  // The ranks share the directory: rank 0 makes it, and all of them learn whether it could.
  together(comm_, [&] {
    if (rank_ == 0) make_directory(dir_);
  });
}

SnapshotSeries::Entry SnapshotSeries::entry_of(std::string file, const SnapshotData& s) {
  Entry entry{std::move(file), s.time, s.n, {}, {}, {}, s.topology, s.cells,
              static_cast<std::uint64_t>(s.nodes_per_cell)};
  for (const auto& v : s.vectors)
    if (v.first != "position") entry.vectors.push_back(v.first);
  for (const auto& v : s.labels) entry.labels.push_back(v.first);
  for (const auto& v : s.scalars) entry.scalars.push_back(v.first);
  return entry;
}

void SnapshotSeries::write(const SnapshotData& s) {
  if (size_ > 1) return write_collective(s);
  const std::string name = fmt::format("{:04d}.h5", entries_.size());
  const std::string path = dir_ + "/" + name;
  const std::string tmp = path + ".tmp";
  try {
    write_file(tmp, s);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw OutputError("cannot rename " + tmp + " to " + path);
  }
  entries_.push_back(entry_of(name, s));
  try {
    write_xdmf();
  } catch (...) {
    entries_.pop_back();  // the series on disk still lists the snapshots before this one
    std::remove(path.c_str());
    throw;
  }
}

// write() on several ranks: the same steps as the serial one, each agreed by all ranks; the
// shared files (the rename, series.xmf) are rank 0's.
void SnapshotSeries::write_collective(const SnapshotData& s) {
  check_same_fields(s, comm_);  // so that all ranks throw the next line's error, or none
  if (!s.topology.empty())
    throw std::logic_error("SnapshotSeries: a mesh snapshot (" + s.topology +
                           ") on several ranks: grids are serial only");
  const Rows rows = rows_of(s.n, comm_);
  const std::string name = fmt::format("{:04d}.h5", entries_.size());
  const std::string path = dir_ + "/" + name;
  const std::string tmp = path + ".tmp";
  try {
    write_file_collective(tmp, s, rows, comm_);
    // Every rank has closed the file (its last step was agreed): rank 0 renames it into
    // place, and no rank returns before it is there.
    together(comm_, [&] {
      if (rank_ == 0 && std::rename(tmp.c_str(), path.c_str()) != 0)
        throw OutputError("cannot rename " + tmp + " to " + path);
    });
  } catch (const OutputError&) {
    if (rank_ == 0) std::remove(tmp.c_str());
    throw;
  }
  Entry entry = entry_of(name, s);
  entry.n = rows.total;  // the file's points: the same entry on every rank
  entries_.push_back(std::move(entry));
  try {
    together(comm_, [&] {
      if (rank_ == 0) write_xdmf();
    });
  } catch (...) {
    entries_.pop_back();
    if (rank_ == 0) std::remove(path.c_str());
    throw;
  }
}

void SnapshotSeries::skip(Archive& a) {
  std::vector<Entry> entries;
  a & entries;
}

void SnapshotSeries::archive(Archive& a) {
  a & entries_;
  if (!a.is_loading()) return;
  if (size_ > 1) {
    // Every rank's checkpoint lists the same entries; the directory is rank 0's to tidy.
    together(comm_, [&] {
      if (rank_ != 0) return;
      remove_snapshots_from(dir_, entries_.size());
      if (!entries_.empty()) write_xdmf();
    });
    return;
  }
  remove_snapshots_from(dir_, entries_.size());
  if (!entries_.empty()) write_xdmf();
}

// One XDMF attribute of a snapshot's entry: a dataset of 8-byte numbers, a row per point
// (3 columns for a vector), or per cell for a mesh's scalars and labels.
std::string SnapshotSeries::attribute(const std::string& name, bool vector, const char* number_type,
                                      const Entry& e) {
  const bool per_cell = !e.topology.empty() && !vector;
  return fmt::format(
      "<Attribute Name=\"{0}\" AttributeType=\"{1}\" Center=\"{6}\"><DataItem "
      "Dimensions=\"{2}{3}\" NumberType=\"{4}\" Precision=\"8\" "
      "Format=\"HDF\">{5}:/{0}</DataItem></Attribute>\n",
      name, vector ? "Vector" : "Scalar", per_cell ? e.cells : e.n, vector ? " 3" : "", number_type, e.file,
      per_cell ? "Cell" : "Node");
}

void SnapshotSeries::write_xdmf() const {
  std::string x =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      "<Grid Name=\"" + name_ + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries_) {
    x += fmt::format("<Grid Name=\"{}\" GridType=\"Uniform\">\n<Time Value=\"{:.17g}\"/>\n", e.file,
                     e.time);
    const bool points = e.topology.empty();
    x += fmt::format(
        "<Topology TopologyType=\"{2}\" NumberOfElements=\"{0}\" NodesPerElement=\"{3}\">"
        "<DataItem Dimensions=\"{0} {3}\" NumberType=\"Int\" Precision=\"8\" "
        "Format=\"HDF\">{1}:/connectivity</DataItem></Topology>\n",
        points ? e.n : e.cells, e.file, points ? "Polyvertex" : e.topology, points ? 1 : e.nodes_per_cell);
    x += fmt::format(
        "<Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"{} 3\" NumberType=\"Float\" "
        "Precision=\"8\" Format=\"HDF\">{}:/position</DataItem></Geometry>\n",
        e.n, e.file);
    for (const auto& f : e.vectors) x += attribute(f, true, "Float", e);
    for (const auto& f : e.labels) x += attribute(f, false, "Int", e);
    for (const auto& f : e.scalars) x += attribute(f, false, "Float", e);
    x += "</Grid>\n";
  }
  x += "</Grid>\n</Domain>\n</Xdmf>\n";
  write_file_atomically(dir_ + "/series.xmf", x);
}

}  // namespace ignis::io
