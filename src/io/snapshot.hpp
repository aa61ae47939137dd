// HDF5 snapshots (one file per output time) and the XDMF series that lets ParaView and
// meshio open them. A snapshot is written as NNNN.h5.tmp, closed with every HDF5 call
// checked, and renamed into place; series.xmf is then rewritten atomically: both readers only
// ever see complete files, and a run that dies keeps every snapshot written before.
// A run over several MPI ranks writes one file per output time too, collectively: its
// datasets are the ranks' rows in rank order, as one rank would have written them.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "src/io/archive.hpp"

namespace ignis::io {

// One snapshot as flat arrays; vectors are padded to 3 components for XDMF. The vector named
// "position" is the geometry: n points (particles), or the n nodes of a mesh of cells (the
// grid's leaves), whose scalars and labels are then per cell.
struct SnapshotData {
  double time = 0;
  std::size_t n = 0;
  std::vector<std::pair<std::string, std::vector<double>>> vectors;  // n x 3 each
  std::vector<std::pair<std::string, std::vector<double>>> scalars;
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> labels;  // material, id, ...
  // A mesh: its XDMF topology ("Polyline", "Quadrilateral", "Hexahedron"), its cells and
  // their node indices (nodes_per_cell each); an empty topology means points.
  std::string topology;
  std::size_t cells = 0;
  int nodes_per_cell = 0;
  std::vector<std::int64_t> connectivity;
  std::size_t rows() const { return topology.empty() ? n : cells; }  // of scalars and labels
};

// The bytes of a snapshot's datasets (the file adds about a kilobyte of headers).
std::size_t snapshot_bytes(const SnapshotData& s);

class SnapshotSeries {
 public:
  // RUN_DIR/snapshots ("particles"), RUN_DIR/grid ("grid"); `name` is the series' in ParaView.
  // `comm`: the ranks that write the series together. MPI_COMM_SELF (or any communicator of
  // one rank) is the serial writer, which needs no MPI_Init; a larger one needs MPI running,
  // and the constructor, write and archive are then collective on it.
  explicit SnapshotSeries(std::string directory, std::string name = "particles",
                          MPI_Comm comm = MPI_COMM_SELF);
  // Writes NNNN.h5 and rewrites series.xmf, so the series stays valid if the run dies later.
  // Throws OutputError (run_directory.hpp) naming the file. On several ranks each passes its
  // own particles (s.n of them) and the file holds them all, rank 0's first; every rank
  // passes the same time and fields (names, order) or all throw std::logic_error, as they
  // do for a mesh (topology set: grids are serial only). A failure on any rank throws
  // OutputError on every rank.
  void write(const SnapshotData& s);
  std::size_t count() const { return entries_.size(); }
  // A continued run: the entries of its checkpoint; snapshot files past them are removed.
  void archive(Archive& a);
  // Reads past a series' entries in a checkpoint, touching no file (a rank that loads the
  // state of a series another rank writes).
  static void skip(Archive& a);

 private:
  struct Entry {
    std::string file;
    double time;
    std::uint64_t n;
    std::vector<std::string> vectors, scalars, labels;
    std::string topology;
    std::uint64_t cells = 0, nodes_per_cell = 0;
    void archive(Archive& a) { a & file & time & n & vectors & scalars & labels & topology & cells & nodes_per_cell; }
  };
  static Entry entry_of(std::string file, const SnapshotData& s);
  void write_collective(const SnapshotData& s);
  void write_xdmf() const;
  static std::string attribute(const std::string& name, bool vector, const char* number_type,
                               const Entry& e);
  std::string dir_, name_;
  std::vector<Entry> entries_;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
};

}  // namespace ignis::io
