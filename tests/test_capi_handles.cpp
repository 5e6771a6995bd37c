// Handles are index + generation: a destroyed handle is refused always, even
// when a newer object sits at the freed object's address; and a caller built
// against another header is refused at its first world.
#include <doctest/doctest.h>

#include <set>
#include <string>
#include <vector>

#include "../capi/handles.hpp"
#include "breccia/breccia.h"

namespace {

std::string last() { return brc_last_error_message(); }

brc_world* new_world() {
  brc_world_def def;
  REQUIRE(brc_world_def_default(&def) == BRC_OK);
  brc_world* w = nullptr;
  REQUIRE(brc_world_create(&def, &w) == BRC_OK);
  return w;
}

}  // namespace

TEST_CASE("the handle table refuses a stale token for an object at the same address") {
  breccia::capi::HandleTable<int> t;
  int object = 7;
  void* first = t.add(&object);
  CHECK(t.find(first) == &object);
  t.remove(first);
  CHECK(t.find(first) == nullptr);
  void* second = t.add(&object);  // the same address, and the same slot
  CHECK(second != first);
  CHECK(t.find(second) == &object);
  CHECK(t.find(first) == nullptr);  // an address registry would take it for `second`
  t.remove(first);                  // removing a stale token leaves the live one
  CHECK(t.find(second) == &object);
  CHECK(t.find(nullptr) == nullptr);
  CHECK(t.find(&object) == nullptr);  // an address is not a token
}

TEST_CASE("create/destroy/create: every stale world handle gives BRC_INVALID_HANDLE") {
  // glibc hands a freed block of the same size straight back, so the old
  // address registry took each stale handle for the next world.
  std::vector<brc_world*> stale;
  std::set<brc_world*> seen;
  brc_world* w = new_world();
  for (int k = 0; k < 50; ++k) {
    REQUIRE(brc_world_destroy(w) == BRC_OK);
    stale.push_back(w);
    w = new_world();
    CHECK(seen.insert(w).second);  // never a handle given out before
  }
  brc_counts c;
  for (brc_world* s : stale) {
    CHECK(s != w);
    CHECK(brc_world_is_valid(s) == 0);
    CHECK(brc_world_get_counts(s, &c) == BRC_INVALID_HANDLE);
    CHECK(brc_world_step(s, 1) == BRC_INVALID_HANDLE);
    CHECK(brc_world_destroy(s) == BRC_INVALID_HANDLE);
    CHECK(last().find("not a live handle") != std::string::npos);
  }
  CHECK(brc_world_is_valid(w) == 1);
  CHECK(brc_world_get_counts(w, &c) == BRC_OK);
  CHECK(brc_world_destroy(w) == BRC_OK);
  CHECK(brc_world_is_valid(w) == 0);
  CHECK(brc_world_is_valid(nullptr) == 0);
}

TEST_CASE("brc_world_is_valid neither sets nor clears the error message") {
  brc_counts c;
  CHECK(brc_world_get_counts(nullptr, &c) == BRC_INVALID_HANDLE);
  const std::string msg = last();
  brc_world* w = new_world();
  CHECK(brc_world_get_counts(nullptr, &c) == BRC_INVALID_HANDLE);
  CHECK(brc_world_is_valid(w) == 1);
  CHECK(brc_world_is_valid(nullptr) == 0);
  CHECK(last() == msg);
  CHECK(brc_world_destroy(w) == BRC_OK);
}

TEST_CASE("stale scenario handles are refused after a new scenario is made") {
  brc_scenario* a = nullptr;
  REQUIRE(brc_scenario_paper(1, &a) == BRC_OK);
  CHECK(brc_scenario_is_valid(a) == 1);
  REQUIRE(brc_scenario_destroy(a) == BRC_OK);
  brc_scenario* b = nullptr;
  REQUIRE(brc_scenario_paper(1, &b) == BRC_OK);
  CHECK(b != a);
  CHECK(brc_scenario_is_valid(a) == 0);
  brc_scenario_info info;
  CHECK(brc_scenario_get_info(a, &info) == BRC_INVALID_HANDLE);
  CHECK(brc_scenario_get_info(b, &info) == BRC_OK);
  CHECK(brc_scenario_destroy(b) == BRC_OK);
}

TEST_CASE("a caller of another ABI is refused at its first world, with both versions named") {
  brc_world_def def;
  REQUIRE(brc_world_def_default(&def) == BRC_OK);
  brc_world* w = reinterpret_cast<brc_world*>(&def);  // must be cleared
  CHECK(brc_world_create_abi(BRC_ABI_VERSION + 1, &def, &w) == BRC_INVALID_ARGUMENT);
  CHECK(w == nullptr);
  const std::string want = "ABI mismatch: the caller was compiled against breccia.h of ABI version " +
                           std::to_string(BRC_ABI_VERSION + 1) + ", this library has ABI version " +
                           std::to_string(BRC_ABI_VERSION);
  CHECK(last().find(want) != std::string::npos);
  CHECK(brc_world_create_abi(BRC_ABI_VERSION - 1, &def, &w) == BRC_INVALID_ARGUMENT);
  CHECK(brc_world_create_abi(BRC_ABI_VERSION, &def, &w) == BRC_OK);
  CHECK(brc_world_destroy(w) == BRC_OK);

  brc_scenario* sc = nullptr;
  REQUIRE(brc_scenario_paper(1, &sc) == BRC_OK);
  brc_world* t = nullptr;
  CHECK(brc_world_create_test_abi(BRC_ABI_VERSION + 1, sc, 0, 1, &t) == BRC_INVALID_ARGUMENT);
  CHECK(t == nullptr);
  CHECK(last().find("ABI mismatch") != std::string::npos);
  CHECK(brc_scenario_destroy(sc) == BRC_OK);
}
