// src/leo/catalogue_file.cpp: see catalogue_file.hpp.
#include "orbmaint/io/leo/catalogue_file.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "orbmaint/io/output_file.hpp"

namespace orbmaint::leo {

std::size_t blocks_per_config(const CatalogueSpec& spec) { return (spec.n_band() + kBlockBands - 1) / kBlockBands; }

std::size_t block_count(const CatalogueSpec& spec) { return spec.n_config() * blocks_per_config(spec); }

Block block_of(const CatalogueSpec& spec, std::size_t k) {
  const std::size_t per = blocks_per_config(spec);
  Block b;
  b.config = k / per;
  b.first_band = (k % per) * kBlockBands;
  b.bands = std::min(kBlockBands, spec.n_band() - b.first_band);
  return b;
}

// Interim writer: gathers the blocks and encodes the file at close (to be replaced by a streamed one).
struct CatalogueWriter::Impl {
  std::string path;
  const CatalogueSpec* spec;
  std::vector<PointValues> results;
};

CatalogueWriter::CatalogueWriter(const std::string& path, const CatalogueSpec& spec)
    : impl_(new Impl{path, &spec, std::vector<PointValues>(spec.n_config() * spec.n_band())}) {}

CatalogueWriter::~CatalogueWriter() { delete impl_; }

void CatalogueWriter::write_block(std::size_t k, const double* values) {
  const Block b = block_of(*impl_->spec, k);
  const std::size_t w = impl_->spec->layout().width();
  for (std::size_t j = 0; j < b.bands; ++j)
    impl_->results[b.config * impl_->spec->n_band() + b.first_band + j].assign(values + j * w, values + (j + 1) * w);
}

void CatalogueWriter::close() { io::write_file_synced(impl_->path, encode_catalogue(*impl_->spec, impl_->results)); }

}  // namespace orbmaint::leo
