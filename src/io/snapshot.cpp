#include "src/io/snapshot.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <numeric>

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

void write_file(const std::string& path, const SnapshotData& s) {
  silence_hdf5();
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw OutputError("cannot create " + path);
  // No modification times in the objects: the same state gives the same bytes (a restart
  // is compared with the uninterrupted run file by file).
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!dcpl.valid() || H5Pset_obj_track_times(dcpl.get(), false) < 0)
    throw OutputError("HDF5: cannot set the dataset properties for " + path);
  {
    const hsize_t one = 1;
    Handle aspace(H5Screate_simple(1, &one, nullptr), H5Sclose);
    Handle attr(H5Acreate2(file.get(), "time", H5T_NATIVE_DOUBLE, aspace.get(), H5P_DEFAULT,
                           H5P_DEFAULT),
                H5Aclose);
    if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &s.time) < 0)
      throw OutputError("cannot write the time attribute to " + path);
  }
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

}  // namespace

std::size_t snapshot_bytes(const SnapshotData& s) {
  return 8 * (3 * s.vectors.size() * s.n + (s.scalars.size() + s.labels.size()) * s.rows() +
              (s.topology.empty() ? s.n : s.connectivity.size()));
}

SnapshotSeries::SnapshotSeries(std::string directory, std::string name)
    : dir_(std::move(directory)), name_(std::move(name)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw OutputError("cannot create " + dir_ + ": " + ec.message());
}

void SnapshotSeries::write(const SnapshotData& s) {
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
  Entry entry{name, s.time, s.n, {}, {}, {}, s.topology, s.cells, static_cast<std::uint64_t>(s.nodes_per_cell)};
  for (const auto& v : s.vectors)
    if (v.first != "position") entry.vectors.push_back(v.first);
  for (const auto& v : s.labels) entry.labels.push_back(v.first);
  for (const auto& v : s.scalars) entry.scalars.push_back(v.first);
  entries_.push_back(std::move(entry));
  try {
    write_xdmf();
  } catch (...) {
    entries_.pop_back();  // the series on disk still lists the snapshots before this one
    std::remove(path.c_str());
    throw;
  }
}

void SnapshotSeries::archive(Archive& a) {
  a & entries_;
  if (!a.is_loading()) return;
  // Snapshots the interrupted run wrote after its checkpoint are written again.
  for (std::size_t k = entries_.size();; ++k) {
    const std::string path = fmt::format("{}/{:04d}.h5", dir_, k);
    if (!std::filesystem::exists(path)) break;
    std::filesystem::remove(path);
  }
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
