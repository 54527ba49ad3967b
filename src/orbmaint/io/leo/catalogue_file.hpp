// orbmaint/io/leo/catalogue_file.hpp: the catalogue's HDF5 file, written block by block.
//
// The layout (README "The catalogue file"): dimensions td, bbar, pbar, band (and horizon) whose
// scales hold their values (band: the ordered band in km); label on (td, bbar, pbar) and dr, eth
// on band as auxiliary coordinates; every per-point variable on (td, bbar, pbar, band[, horizon]);
// the resolved run file as the scalar string dataset run_config; CF global attributes.
//
// Points are computed, made durable (checkpoint) and written in blocks: one configuration and a
// run of up to kBlockBands consecutive bands. A block is one chunk of every per-point dataset
// (shuffled and deflated when it holds at least 512 values), so each chunk is written once, with one hyperslab per
// dataset, in whatever order blocks finish (threads, MPI ranks, a resumed checkpoint), and memory
// holds a block, never the grid. The values do not depend on the order; the bytes depend only on
// it (no object carries a time). Catalogue::open/read (catalogue.hpp) read the file back, one
// configuration's chunks at a time.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "orbmaint/io/leo/catalogue.hpp"

namespace orbmaint::leo {

inline constexpr std::size_t kBlockBands = 1024;

// Block k of a catalogue: configuration `config`, bands [first_band, first_band + bands).
// Blocks are numbered configuration-major, so block order is point order (config * n_band + band).
struct Block {
  std::size_t config = 0, first_band = 0, bands = 0;
};
std::size_t blocks_per_config(const CatalogueSpec& spec);
// The values of one grid axis ('t': T/D, 'b': B_bar, 'p': p_bar), the coordinate of its dimension.
std::vector<double> grid_axis(const CatalogueSpec& spec, char axis);
std::size_t block_count(const CatalogueSpec& spec);
Block block_of(const CatalogueSpec& spec, std::size_t k);

class CatalogueWriter {
 public:
  // Creates `path` (replacing it) with every coordinate, dataset and attribute of spec's layout;
  // the per-point values are written by write_block. std::runtime_error on failure.
  CatalogueWriter(const std::string& path, const CatalogueSpec& spec);
  ~CatalogueWriter();
  CatalogueWriter(const CatalogueWriter&) = delete;
  CatalogueWriter& operator=(const CatalogueWriter&) = delete;

  // The records of block k: block_of(spec, k).bands * spec.layout().width() doubles, band by band,
  // each as compute_values gives it. Each block is written once, in any order.
  void write_block(std::size_t k, const double* values);
  // Every block written: the attributes that depend on the values, then flush and close.
  // std::runtime_error on failure (a full disk included).
  void close();

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace orbmaint::leo
