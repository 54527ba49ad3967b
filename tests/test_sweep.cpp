// tests/test_sweep.cpp: how the block sweep cuts a batch into compute calls.
#include <catch2/catch.hpp>

#include <cstddef>
#include <vector>

#include "orbmaint/io/block_sweep.hpp"

using orbmaint::sweep::call_starts;

TEST_CASE("a batch's calls cover every point once, shrink towards its end and are never shorter than 16",
          "[sweep]") {
  for (std::size_t group : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{15}, std::size_t{16},
                            std::size_t{17}, std::size_t{64}, std::size_t{1024}})
    for (int threads : {0, 1, 2, 3, 8, 64})
      for (std::size_t total : {std::size_t{0}, std::size_t{1}, std::size_t{15}, std::size_t{16}, std::size_t{17},
                                std::size_t{50}, std::size_t{987}, std::size_t{1025}, std::size_t{2625},
                                std::size_t{100000}}) {
        INFO("total " << total << ", threads " << threads << ", group " << group);
        const std::vector<std::size_t> s = call_starts(total, threads, group);
        REQUIRE(s.size() >= 1);
        CHECK(s.front() == 0);
        CHECK(s.back() == total);
        const std::size_t most = group == 0 ? 1 : group, least = most < 16 ? most : 16;
        for (std::size_t c = 0; c + 1 < s.size(); ++c) {
          const std::size_t size = s[c + 1] - s[c];
          CHECK(size > 0);
          // At most `group`, except that a rest shorter than least joins the last call.
          CHECK(size < most + least);
          if (c + 2 < s.size()) {
            CHECK(size <= most);
            CHECK(size >= least);
          } else {
            CHECK((size >= least || s.size() == 2));  // the last call: short only if it is the only one
          }
          if (c + 2 < s.size()) CHECK(s[c + 2] - s[c + 1] <= size + least);  // shrinking (up to the rest)
        }
      }
  // 2625 points on 2 threads in calls of 64: full calls first, short ones at the end.
  const std::vector<std::size_t> s = call_starts(2625, 2, 64);
  CHECK(s[1] - s[0] == 64);
  CHECK(s[s.size() - 1] - s[s.size() - 2] < 32);
  // 50 points on 2 threads: no call of 2 points after three of 16.
  const std::vector<std::size_t> f = call_starts(50, 2, 64);
  CHECK(f == std::vector<std::size_t>{0, 16, 32, 50});
}
