// tests/test_catalogue_file.cpp: the streamed catalogue writer and the slice-reading Catalogue.
//
// The writer's files for the same records, blocks written in and out of order and across several
// blocks per configuration, hold the same values (and, for the same order, the same bytes); a
// catalogue read one configuration at a time equals one read whole.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "orbmaint/io/leo/catalogue.hpp"
#include "orbmaint/io/leo/catalogue_file.hpp"

using namespace orbmaint::leo;

namespace {

// A 2 x 1 x 2 grid with `bands` bands, mission values and two horizons; made-up records whose
// every value depends on (configuration, band, field), so a misplaced value shows.
CatalogueSpec spec_with(std::size_t bands) {
  nlohmann::json j = {{"grid", {{"td", {75, 100}}, {"b_kg_m2", {150}}, {"isp_s", {100, 1000}}}},
                      {"bands", {{"dr", nlohmann::json::array()}}},
                      {"horizons", {5, 10}},
                      {"settle_window", 2},
                      {"dry_mass", 0.5},
                      {"trust", {{"error_estimate", false}, {"conditioning", false}}}};
  for (std::size_t b = 0; b < bands; ++b) j["bands"]["dr"].push_back(1e-3 * static_cast<double>(b + 1) / bands);
  return read_catalogue_spec(j, "config");
}

std::vector<PointValues> records(const CatalogueSpec& s) {
  const RecordLayout l = s.layout();
  std::vector<PointValues> out;
  for (std::size_t c = 0; c < s.n_config(); ++c)
    for (std::size_t b = 0; b < s.n_band(); ++b) {
      PointValues v(l.width());
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = 1e-3 * static_cast<double>(c * 7 + b) + 1e-6 * i;
      for (std::size_t h = 0; h <= l.horizons; ++h) {
        const std::size_t at = h == 0 ? 0 : l.horizon_offset(h - 1);
        v[at + kBurns] = static_cast<double>(b % 5);
        v[at + kSlides] = static_cast<double>(c);
        v[at + kStatus] = static_cast<double>((b + c + h) % 5);
        v[at + kErrEst] = b % 3 == 0 ? std::nan("") : v[at + kErrEst];
      }
      v[l.mission_offset() + kSettledActband] = b % 2 ? std::nan("") : 0.001;
      out.push_back(v);
    }
  return out;
}

std::vector<double> block_values(const CatalogueSpec& s, const std::vector<PointValues>& r, std::size_t k) {
  const Block b = block_of(s, k);
  std::vector<double> out;
  for (std::size_t j = 0; j < b.bands; ++j) {
    const PointValues& v = r[b.config * s.n_band() + b.first_band + j];
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::string temp_path(const char* name) { return "/tmp/orbmaint-test-" + std::to_string(::getpid()) + "-" + name; }

void write_file(const std::string& path, const CatalogueSpec& s, const std::vector<PointValues>& r, bool reversed) {
  CatalogueWriter w(path, s);
  const std::size_t n = block_count(s);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = reversed ? n - 1 - i : i;
    w.write_block(k, block_values(s, r, k).data());
  }
  w.close();
}

// Every point and mission value of a catalogue read back at horizon h, as bits.
std::vector<std::string> read_back(const std::string& path, double horizon) {
  const Catalogue c = Catalogue::load(path, horizon);
  std::vector<std::string> out;
  for (std::size_t config = 0; config < c.spec.n_config(); ++config)
    for (std::size_t b = 0; b < c.spec.n_band(); ++b) {
      const PointRecord& q = c.at(config, b);
      out.emplace_back(reinterpret_cast<const char*>(q.data()), sizeof(double) * q.size());
      const auto& m = c.mission_at(config, b);
      out.emplace_back(reinterpret_cast<const char*>(m.data()), sizeof(double) * m.size());
    }
  return out;
}

}  // namespace

TEST_CASE("the streamed writer gives the same values for any block order, and the same bytes for the same order",
          "[catalogue_file]") {
  const CatalogueSpec s = spec_with(2 * kBlockBands + 5);  // three blocks per configuration, the last short
  REQUIRE(blocks_per_config(s) == 3);
  const std::vector<PointValues> r = records(s);
  const std::string forward = temp_path("forward.h5"), again = temp_path("again.h5"), backward = temp_path("back.h5");
  write_file(forward, s, r, false);
  write_file(again, s, r, false);
  write_file(backward, s, r, true);
  CHECK(bytes_of(forward) == bytes_of(again));  // no object times: the same run, the same bytes
  for (double h : {5.0, 10.0}) {
    CHECK(read_back(backward, h) == read_back(forward, h));
  }
  // The values are the records' (a horizon's record, the mission values), not just equal to each other.
  const Catalogue c = Catalogue::load(forward, 10.0);
  const std::size_t last = s.n_band() - 1;
  CHECK(c.at(3, last)[kActband] == r[3 * s.n_band() + last][s.layout().horizon_offset(1) + kActband]);
  CHECK(c.mission_at(1, 2)[kSettledActband] == 0.001);
  for (const std::string& p : {forward, again, backward}) std::remove(p.c_str());
}

TEST_CASE("a catalogue read one configuration at a time equals one read whole", "[catalogue_file]") {
  const CatalogueSpec s = spec_with(7);
  const std::vector<PointValues> r = records(s);
  const std::string path = temp_path("slices.h5");
  write_file(path, s, r, false);
  const Catalogue whole = Catalogue::load(path, 5.0);
  Catalogue part = Catalogue::open(path, 5.0);
  CHECK(part.configs.empty());
  CHECK_THROWS_AS(part.at(2, 0), std::out_of_range);
  part.read({2});
  part.read({2, 0});  // 2 is not read twice
  CHECK(part.configs == std::vector<std::size_t>{2, 0});
  CHECK(part.points.size() == 2 * s.n_band());
  for (std::size_t config : {0, 2})
    for (std::size_t b = 0; b < s.n_band(); ++b) {
      CHECK(part.at(config, b)[kActband] == whole.at(config, b)[kActband]);
      CHECK(part.at(config, b)[kStatus] == whole.at(config, b)[kStatus]);
    }
  CHECK(!part.has(1));
  std::remove(path.c_str());
}

TEST_CASE("the writer reports a file it cannot create in one line", "[catalogue_file]") {
  const CatalogueSpec s = spec_with(3);
  try {
    CatalogueWriter w("/nonexistent-directory/x.h5", s);
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    CHECK(what.find("cannot write '/nonexistent-directory/x.h5'") == 0);
    CHECK(what.find('\n') == std::string::npos);
  }
}

TEST_CASE("every block must be written exactly once", "[catalogue_file]") {
  const CatalogueSpec s = spec_with(3);
  const std::vector<PointValues> r = records(s);
  const std::string path = temp_path("once.h5");
  CatalogueWriter w(path, s);
  w.write_block(0, block_values(s, r, 0).data());
  CHECK_THROWS_AS(w.write_block(0, block_values(s, r, 0).data()), std::logic_error);
  CHECK_THROWS_AS(w.close(), std::logic_error);
  std::remove(path.c_str());
}

TEST_CASE("a full disk is one line from the writer, not a crash or a partial success", "[catalogue_file]") {
  const CatalogueSpec s = spec_with(2 * kBlockBands);
  const std::vector<PointValues> r = records(s);
  REQUIRE(::access("/dev/full", W_OK) == 0);  // Linux's always-full device
  try {
    write_file("/dev/full", s, r, false);
    FAIL("writing to /dev/full succeeded");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    CHECK(what.find("cannot write '/dev/full'") == 0);
    CHECK(what.find('\n') == std::string::npos);
  }
}
