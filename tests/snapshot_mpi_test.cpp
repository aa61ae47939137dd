// Snapshots of a run over several MPI ranks: one HDF5 file per output time, written
// collectively, holding the ranks' rows in rank order exactly as the serial writer writes
// the same particles. Registered as snapshot_mpi_test_np1 and _np2 (mpiexec -np 1, 2).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <mpi.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/io/archive.hpp"
#include "src/io/run_directory.hpp"
#include "src/io/snapshot.hpp"

using namespace ignis;
namespace fs = std::filesystem;

namespace {

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int world_size() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

// Rank 0's string on every rank.
std::string broadcast(std::string s) {
  std::uint64_t n = s.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  s.resize(n);
  MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  return s;
}

// A fresh directory all ranks use: each rank is a process of its own id, so rank 0 names it.
std::string shared_dir(const std::string& name) {
  std::string dir;
  if (world_rank() == 0) {
    const std::string leaf = "ignis_snapshot_mpi_" + name + "_" + std::to_string(::getpid());
    dir = (fs::temp_directory_path() / leaf).string();
    fs::remove_all(dir);
  }
  return broadcast(dir);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Rank r's particles in snapshot k: their number and values depend on the rank (ids
// 1000 r + i); in snapshot 1, rank 1 has none.
std::size_t rows_on(int r, int k) { return k == 1 && r == 1 ? 0 : 3 + 2 * static_cast<std::size_t>(r); }

io::SnapshotData particles(int r, int k) {
  io::SnapshotData s;
  s.time = 0.25 * (k + 1);
  s.n = rows_on(r, k);
  s.vectors = {{"position", {}}, {"velocity", {}}};
  s.labels = {{"material", {}}, {"id", {}}};
  s.scalars = {{"pressure", {}}, {"density", {}}};
  for (std::size_t i = 0; i < s.n; ++i) {
    const double id = 1000.0 * r + static_cast<double>(i);
    for (double x : {id, 0.5 * id + k, -id}) s.vectors[0].second.push_back(x);
    for (double v : {1.0 * k, 1.0 * r, 0.125 * static_cast<double>(i)}) s.vectors[1].second.push_back(v);
    s.labels[0].second.push_back(r);
    s.labels[1].second.push_back(static_cast<std::int64_t>(id));
    s.scalars[0].second.push_back(1.5 * id + k);
    s.scalars[1].second.push_back(1700.0 + r);
  }
  return s;
}

template <class Fields>
void append(Fields& to, const Fields& from) {
  for (std::size_t f = 0; f < from.size(); ++f)
    to[f].second.insert(to[f].second.end(), from[f].second.begin(), from[f].second.end());
}

// What one rank holding every rank's particles would pass: the ranks' rows in rank order.
io::SnapshotData concatenated(int ranks, int k) {
  io::SnapshotData all = particles(0, k);
  for (int r = 1; r < ranks; ++r) {
    const io::SnapshotData p = particles(r, k);
    all.n += p.n;
    append(all.vectors, p.vectors);
    append(all.labels, p.labels);
    append(all.scalars, p.scalars);
  }
  return all;
}

// A dataset as stored: its shape, its type's class and size, and its bytes.
struct Dataset {
  std::vector<hsize_t> dims;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t type_size = 0;
  std::vector<char> bytes;
  std::vector<double> values;  // converted by HDF5
  bool operator==(const Dataset& o) const {
    return dims == o.dims && type_class == o.type_class && type_size == o.type_size && bytes == o.bytes;
  }
};

struct File {
  double time = -1;
  std::map<std::string, Dataset> datasets;
};

// Every dataset of a snapshot and its time attribute, read with the serial HDF5 calls.
File read_snapshot(const std::string& path) {
  File out;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + path);
  const hid_t attr = H5Aopen(f, "time", H5P_DEFAULT);
  if (attr >= 0) {
    H5Aread(attr, H5T_NATIVE_DOUBLE, &out.time);
    H5Aclose(attr);
  }
  H5G_info_t info;
  H5Gget_info(f, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256] = {};
    H5Lget_name_by_idx(f, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    const hid_t space = H5Dget_space(d), type = H5Dget_type(d);
    Dataset& ds = out.datasets[name];
    ds.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    H5Sget_simple_extent_dims(space, ds.dims.data(), nullptr);
    ds.type_class = H5Tget_class(type);
    ds.type_size = H5Tget_size(type);
    const auto points = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    ds.bytes.resize(points * ds.type_size + 1);  // + 1: never an empty buffer
    ds.values.resize(points + 1);
    H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ds.bytes.data());
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, ds.values.data());
    ds.values.pop_back();
    H5Tclose(type);
    H5Sclose(space);
    H5Dclose(d);
  }
  H5Fclose(f);
  return out;
}

// A series' entries (what a checkpoint stores of it).
std::string entries(io::SnapshotSeries& series) {
  io::Archive a = io::Archive::saving();
  series.archive(a);
  return a.bytes();
}

void expect_dataset(const File& f, const std::string& name, std::vector<hsize_t> dims,
                    const std::vector<double>& values) {
  const auto it = f.datasets.find(name);
  ASSERT_NE(it, f.datasets.end()) << name;
  EXPECT_EQ(it->second.dims, dims) << name;
  EXPECT_EQ(it->second.values, values) << name;
}

// Rank 0: snapshot k of the series in dir holds the ranks' particles in rank order, and is
// dataset for dataset the serial writer's file in serial_dir.
void check_snapshot(const std::string& dir, const std::string& serial_dir, int ranks, int k) {
  const std::string name = "/000" + std::to_string(k) + ".h5";
  const File f = read_snapshot(dir + name);
  const io::SnapshotData all = concatenated(ranks, k);
  const hsize_t n = all.n;
  EXPECT_EQ(f.time, all.time);
  for (const auto& [field, v] : all.vectors) expect_dataset(f, field, {n, 3}, v);
  for (const auto& [field, v] : all.labels)
    expect_dataset(f, field, {n}, std::vector<double>(v.begin(), v.end()));
  for (const auto& [field, v] : all.scalars) expect_dataset(f, field, {n}, v);
  std::vector<double> vertices(n);
  for (hsize_t i = 0; i < n; ++i) vertices[i] = static_cast<double>(i);
  expect_dataset(f, "connectivity", {n}, vertices);
  EXPECT_EQ(f.datasets.size(), 7u);
  EXPECT_EQ(f.datasets.at("id").type_class, H5T_INTEGER);
  EXPECT_FALSE(fs::exists(dir + name + ".tmp"));

  const File serial = read_snapshot(serial_dir + name);
  EXPECT_EQ(serial.time, f.time);
  ASSERT_EQ(serial.datasets.size(), f.datasets.size());
  for (const auto& [field, d] : serial.datasets) {
    ASSERT_TRUE(f.datasets.count(field)) << field;
    EXPECT_TRUE(f.datasets.at(field) == d) << field << " differs from the serial writer's";
  }
}

TEST(SnapshotMpi, OneFileHoldsTheRanksRowsInRankOrder) {
  const int rank = world_rank(), ranks = world_size();
  const std::string dir = shared_dir("order");
  io::SnapshotSeries series(dir + "/mpi", "particles", MPI_COMM_WORLD);
  series.write(particles(rank, 0));
  series.write(particles(rank, 1));  // rank 1, if there is one, has no particles
  EXPECT_EQ(series.count(), 2u);
  // The same entries on every rank (global counts): a checkpoint of any rank continues it.
  const std::string mine = entries(series);
  EXPECT_EQ(broadcast(mine), mine) << "rank " << rank;
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank != 0) return;

  // The serial writer given the concatenation writes the same datasets, entries and series.
  io::SnapshotSeries serial(dir + "/serial");
  serial.write(concatenated(ranks, 0));
  serial.write(concatenated(ranks, 1));
  EXPECT_EQ(entries(serial), mine);
  for (int k = 0; k < 2; ++k) check_snapshot(dir + "/mpi", dir + "/serial", ranks, k);
  const std::string xmf = read_text(dir + "/mpi/series.xmf");
  EXPECT_EQ(xmf, read_text(dir + "/serial/series.xmf"));
  for (int k = 0; k < 2; ++k) {
    const std::size_t n = concatenated(ranks, k).n;
    EXPECT_NE(xmf.find("NumberOfElements=\"" + std::to_string(n) + "\""), std::string::npos) << n;
    EXPECT_NE(xmf.find("Dimensions=\"" + std::to_string(n) + " 3\""), std::string::npos) << n;
  }
}

TEST(SnapshotMpi, RanksThatPassDifferentFieldsThrowOnEveryRank) {
  if (world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  const int rank = world_rank();
  const std::string dir = shared_dir("fields");
  io::SnapshotSeries series(dir, "particles", MPI_COMM_WORLD);
  io::SnapshotData renamed = particles(rank, 0);
  if (rank == 1) renamed.scalars[1].first = "temperature";
  EXPECT_THROW(series.write(renamed), std::logic_error) << "rank " << rank;
  io::SnapshotData reordered = particles(rank, 0);
  if (rank == 1) std::swap(reordered.labels[0], reordered.labels[1]);
  EXPECT_THROW(series.write(reordered), std::logic_error) << "rank " << rank;
  io::SnapshotData later = particles(rank, 0);
  if (rank == 1) later.time += 1;
  EXPECT_THROW(series.write(later), std::logic_error) << "rank " << rank;
  EXPECT_EQ(series.count(), 0u);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) {
  EXPECT_FALSE(fs::exists(dir + "/0000.h5") || fs::exists(dir + "/0000.h5.tmp"));
  }
  // The series is still usable.
  series.write(particles(rank, 0));
  EXPECT_EQ(series.count(), 1u);
}

TEST(SnapshotMpi, MeshSnapshotsAreSerialOnly) {
  if (world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  io::SnapshotSeries series(shared_dir("mesh"), "grid", MPI_COMM_WORLD);
  io::SnapshotData mesh;
  mesh.n = 2;
  mesh.vectors = {{"position", {0, 0, 0, 1, 0, 0}}};
  mesh.topology = "Polyline";
  mesh.cells = 1;
  mesh.nodes_per_cell = 2;
  mesh.connectivity = {0, 1};
  mesh.scalars = {{"level", {0}}};
  EXPECT_THROW(series.write(mesh), std::logic_error);
}

// A failure on one rank (rank 0's rename, onto a directory in the way) is every rank's.
TEST(SnapshotMpi, AFailureOnOneRankThrowsOnEveryRank) {
  const int rank = world_rank();
  const std::string dir = shared_dir("failure");
  io::SnapshotSeries series(dir, "particles", MPI_COMM_WORLD);
  if (rank == 0) fs::create_directories(dir + "/0000.h5/in_the_way");
  MPI_Barrier(MPI_COMM_WORLD);
  try {
    series.write(particles(rank, 0));
    ADD_FAILURE() << "no error on rank " << rank;
  } catch (const io::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot rename"), std::string::npos) << e.what();
  }
  EXPECT_EQ(series.count(), 0u);
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) {
    EXPECT_FALSE(fs::exists(dir + "/0000.h5.tmp"));
    fs::remove_all(dir + "/0000.h5");
  }
  MPI_Barrier(MPI_COMM_WORLD);
  series.write(particles(rank, 0));
  EXPECT_EQ(series.count(), 1u);
  if (rank == 0) {
  EXPECT_TRUE(fs::is_regular_file(dir + "/0000.h5"));
  }
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  MPI_Finalize();
  return result;
}
