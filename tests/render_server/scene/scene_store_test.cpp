#include "render_server/scene/scene_store.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <thread>

#include "render_server/scene/scene_error.h"
#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

using ::bathyray::testing::FlatSeabedAsc;

// A flat seabed depth_m deep on a cells x cells grid of 4 m cells; distinct depths give
// distinct ids and, for one grid size, the same memory.
v1::SceneDescription Flat(double depth_m, int cells = 9) {
  v1::SceneDescription scene;
  scene.set_name("flat");
  scene.mutable_terrain()->mutable_file()->set_name("flat.asc");
  scene.mutable_terrain()->mutable_file()->set_content(FlatSeabedAsc(depth_m, cells, 4.0));
  return scene;
}

uint64_t MemoryOf(const v1::SceneDescription& scene) {
  SceneStore probe("", 1);
  return probe.Load(scene)->memory_bytes();
}

// What a build reserves before it parses (the store admits the peak, then holds less).
uint64_t PeakOf(const v1::SceneDescription& scene) {
  const SceneMemoryEstimate estimate = EstimateSceneMemory(scene, 0);
  return std::max(estimate.build_bytes, estimate.held_bytes);
}

// Ids passed to the eviction listener, in order.
struct EvictionLog {
  std::vector<std::string> ids;
  void Attach(SceneStore* store) {
    store->SetEvictionListener([this](const std::string& id) { ids.push_back(id); });
  }
};

TEST(SceneStoreTest, MemoryBytesCountsMeshesAndBvh) {
  SceneStore store("", 4);
  const auto small = store.Load(Flat(20.0, 9));
  const auto large = store.Load(Flat(20.0, 33));
  for (const auto& scene : {small, large}) {
    const uint64_t v = scene->info().vertex_count(), t = scene->info().triangle_count();
    // Our copy and Embree's copy of 12-byte vertices and 12-byte triangles, plus the BVH.
    const uint64_t floor_bytes = 24 * v + (24 + kEmbreeBvhBytesPerTriangle) * t;
    EXPECT_GE(scene->memory_bytes(), floor_bytes);
    // The rest (names, info, object ids, fixed parts) is small.
    EXPECT_LE(scene->memory_bytes(), floor_bytes + 4096);
  }
  // 32 x 32 cells vs 8 x 8: 16 times the triangles.
  EXPECT_EQ(large->info().triangle_count(), 16 * small->info().triangle_count());
  EXPECT_GT(large->memory_bytes(), 12 * small->memory_bytes());
}

TEST(SceneStoreTest, LoadOfHeldContentReturnsTheHeldScene) {
  SceneStore store("", 4);
  const auto first = store.Load(Flat(20.0));
  v1::SceneDescription renamed = Flat(20.0);
  renamed.set_name("another name, same content");
  EXPECT_EQ(store.Load(renamed), first);
  EXPECT_EQ(store.Find(first->id()), first);
  EXPECT_EQ(store.size(), 1u);
  EXPECT_EQ(store.bytes_held(), first->memory_bytes());
  EXPECT_EQ(store.Find(std::string(64, '0')), nullptr);
}

TEST(SceneStoreTest, CountLimitEvictsLeastRecentlyUsedAndFindTouches) {
  SceneStore store("", 2);
  EvictionLog log;
  log.Attach(&store);
  const std::string a = store.Load(Flat(10.0))->id();
  const std::string b = store.Load(Flat(20.0))->id();
  ASSERT_NE(store.Find(a), nullptr);  // A is now more recent than B
  const std::string c = store.Load(Flat(30.0))->id();
  EXPECT_EQ(log.ids, std::vector<std::string>{b});
  EXPECT_NE(store.Find(a), nullptr);
  EXPECT_EQ(store.Find(b), nullptr);
  EXPECT_NE(store.Find(c), nullptr);
  EXPECT_EQ(store.size(), 2u);
  const std::vector<v1::SceneInfo> listed = store.List();
  ASSERT_EQ(listed.size(), 2u);
  std::vector<std::string> listed_ids = {listed[0].scene_id(), listed[1].scene_id()};
  std::vector<std::string> expected_ids = {a, c};
  std::sort(expected_ids.begin(), expected_ids.end());
  EXPECT_EQ(listed_ids, expected_ids);
}

TEST(SceneStoreTest, LoadOfHeldSceneTouchesIt) {
  SceneStore store("", 2);
  EvictionLog log;
  log.Attach(&store);
  const std::string a = store.Load(Flat(10.0))->id();
  const std::string b = store.Load(Flat(20.0))->id();
  store.Load(Flat(10.0));  // A again: B is now the least recently used
  store.Load(Flat(30.0));
  EXPECT_EQ(log.ids, std::vector<std::string>{b});
  EXPECT_NE(store.Find(a), nullptr);
}

TEST(SceneStoreTest, ByteBudgetIsRespectedAfterEveryLoad) {
  const uint64_t one = MemoryOf(Flat(10.0));
  // Room for two held scenes, and for one held beside the next one's build.
  const uint64_t budget = std::max(one * 5 / 2, one + PeakOf(Flat(10.0)));
  ASSERT_LT(budget, 3 * one);
  SceneStore store("", 100, budget);
  EvictionLog log;
  log.Attach(&store);
  std::vector<std::string> ids;
  std::map<std::string, uint64_t> bytes_by_id;
  for (int i = 0; i < 6; ++i) {
    const auto scene = store.Load(Flat(10.0 + i));
    ids.push_back(scene->id());
    bytes_by_id[scene->id()] = scene->memory_bytes();
    EXPECT_LE(store.bytes_held(), budget) << "after load " << i;
    EXPECT_EQ(store.size(), static_cast<size_t>(std::min(i + 1, 2))) << "after load " << i;
    uint64_t sum = 0;  // List(), unlike Find(), leaves the LRU order alone
    for (const v1::SceneInfo& info : store.List()) sum += bytes_by_id.at(info.scene_id());
    EXPECT_EQ(store.bytes_held(), sum);
  }
  EXPECT_EQ(log.ids, std::vector<std::string>(ids.begin(), ids.begin() + 4));
}

TEST(SceneStoreTest, MixedSizesEvictAsManyAsNeeded) {
  const uint64_t small = MemoryOf(Flat(10.0, 9));
  const uint64_t large = MemoryOf(Flat(10.0, 33));
  ASSERT_GT(large, 3 * small);
  // Room for the large one's build beside one small scene.
  SceneStore store("", 100, PeakOf(Flat(4.0, 33)) + small);
  ASSERT_GT(PeakOf(Flat(4.0, 33)), large);
  EvictionLog log;
  log.Attach(&store);
  const std::string s1 = store.Load(Flat(1.0, 9))->id();
  const std::string s2 = store.Load(Flat(2.0, 9))->id();
  const std::string s3 = store.Load(Flat(3.0, 9))->id();
  EXPECT_TRUE(log.ids.empty());
  // The large scene leaves room for one small one: the two oldest go, s3 stays.
  const std::string l = store.Load(Flat(4.0, 33))->id();
  EXPECT_EQ(log.ids, (std::vector<std::string>{s1, s2}));
  EXPECT_NE(store.Find(s3), nullptr);
  EXPECT_EQ(store.bytes_held(), large + small);
}

TEST(SceneStoreTest, SceneLargerThanTheBudgetIsRefusedWithoutEvicting) {
  const uint64_t one = MemoryOf(Flat(10.0));
  const uint64_t large = MemoryOf(Flat(10.0, 33));
  SceneStore store("", 100, 2 * one);
  EvictionLog log;
  log.Attach(&store);
  const std::string a = store.Load(Flat(10.0))->id();
  try {
    store.Load(Flat(10.0, 33));
    ADD_FAILURE() << "a scene larger than the budget was accepted";
  } catch (const SceneStoreFull& e) {
    // Refused from its estimate, before it was parsed.
    EXPECT_EQ(std::string(e.what()), "flat.asc: 33 x 33 cells need about " + FormatBytes(PeakOf(Flat(10.0, 33))) +
                                         " to build; the scene budget is " + FormatBytes(2 * one) +
                                         " (--scene-cache-mb)");
    EXPECT_GT(PeakOf(Flat(10.0, 33)), large);
  }
  EXPECT_TRUE(log.ids.empty());
  EXPECT_NE(store.Find(a), nullptr);
  EXPECT_EQ(store.bytes_held(), one);
}

TEST(SceneStoreTest, EvictedSceneStaysUsableThroughAHeldPointer) {
  SceneStore store("", 1);
  const std::shared_ptr<const Scene> held = store.Load(Flat(25.0));
  const std::string id = held->id();
  store.Load(Flat(40.0));
  ASSERT_EQ(store.Find(id), nullptr);
  // Grid spans 0..32 m north and east; a ray straight down from the surface meets the
  // seabed at 25 m.
  const RayHit hit = held->bvh().Intersect({16.0f, 16.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 100.0f);
  ASSERT_TRUE(hit.hit());
  EXPECT_NEAR(hit.distance_m, 25.0f, 1e-4f);
  EXPECT_EQ(hit.object_id, 0u);
  EXPECT_EQ(held->meshes().size(), 1u);
}

TEST(SceneStoreTest, ReloadAfterEvictionGivesTheSameId) {
  SceneStore store("", 1);
  EvictionLog log;
  log.Attach(&store);
  const std::shared_ptr<const Scene> first = store.Load(Flat(25.0));
  const std::string id = first->id();
  store.Load(Flat(40.0));
  const std::shared_ptr<const Scene> again = store.Load(Flat(25.0));
  EXPECT_EQ(again->id(), id);
  EXPECT_NE(again, first);  // rebuilt, not resurrected
  EXPECT_EQ(again->memory_bytes(), first->memory_bytes());
  EXPECT_EQ(again->info().triangle_count(), first->info().triangle_count());
  EXPECT_EQ(store.Find(id), again);
  ASSERT_EQ(log.ids.size(), 2u);
  EXPECT_EQ(log.ids[0], id);
}

TEST(SceneStoreTest, ListenerRunsOutsideTheLock) {
  SceneStore store("", 1);
  std::vector<std::pair<std::string, size_t>> seen;
  // Calling back into the store would deadlock if the listener ran under its lock.
  store.SetEvictionListener([&](const std::string& id) {
    seen.emplace_back(id, store.size());
    EXPECT_EQ(store.Find(id), nullptr);
  });
  const std::string a = store.Load(Flat(10.0))->id();
  const std::string b = store.Load(Flat(20.0))->id();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].first, a);
  EXPECT_EQ(seen[0].second, 1u);
  store.SetEvictionListener({});
  store.Load(Flat(30.0));
  EXPECT_EQ(seen.size(), 1u);
  EXPECT_EQ(store.Find(b), nullptr);
}

TEST(SceneStoreTest, ExpectedIdIsChecked) {
  SceneStore store("", 4);
  const v1::SceneDescription scene = Flat(20.0);
  const std::string id = ComputeSceneId(scene);
  EXPECT_EQ(store.Load(scene, id)->id(), id);
  const std::string wrong(64, 'e');
  try {
    store.Load(Flat(30.0), wrong);
    ADD_FAILURE() << "wrong expected id accepted";
  } catch (const SceneHashMismatch& e) {
    EXPECT_EQ(e.expected_id(), wrong);
    EXPECT_EQ(e.actual_id(), ComputeSceneId(Flat(30.0)));
    EXPECT_NE(std::string(e.what()).find("scene_id '" + wrong + "'"), std::string::npos);
  }
  EXPECT_EQ(store.size(), 1u);
}

TEST(SceneStoreTest, ConcurrentLoadsOfOneSceneShareOneBuild) {
  SceneStore store("", 4);
  constexpr int kThreads = 8;
  std::vector<std::shared_ptr<const Scene>> results(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&store, &results, i] { results[i] = store.Load(Flat(20.0, 65)); });
  }
  for (std::thread& t : threads) t.join();
  for (const auto& r : results) EXPECT_EQ(r, results[0]);
  EXPECT_EQ(store.size(), 1u);
  EXPECT_EQ(store.bytes_held(), results[0]->memory_bytes());
}

TEST(SceneStoreTest, FailedBuildLeavesNothingBehind) {
  SceneStore store("", 4);
  v1::SceneDescription broken = Flat(20.0);
  broken.mutable_terrain()->mutable_file()->set_content("ncols 3\nnrows x\n");
  EXPECT_THROW(store.Load(broken), SceneError);
  EXPECT_EQ(store.size(), 0u);
  EXPECT_EQ(store.bytes_held(), 0u);
  EXPECT_THROW(store.Load(broken), SceneError);  // tried again, not stuck on the first try
}

TEST(SceneStoreTest, ConcurrentLoadsOfAFailingSceneAllSeeTheError) {
  SceneStore store("", 4);
  v1::SceneDescription broken = Flat(20.0, 65);
  std::string content = broken.terrain().file().content();
  content.replace(content.rfind("-20"), 3, "bad");  // the last cell: parsed after the rest
  broken.mutable_terrain()->mutable_file()->set_content(content);
  constexpr int kThreads = 6;
  std::vector<int> errors(kThreads, 0);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&store, &broken, &errors, i] {
      try {
        store.Load(broken);
      } catch (const SceneError&) {
        errors[i] = 1;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(errors, std::vector<int>(kThreads, 1));
  EXPECT_EQ(store.size(), 0u);
}

TEST(SceneStoreTest, ZeroLimitsAreRefused) {
  EXPECT_THROW(SceneStore("", 0), std::invalid_argument);
  EXPECT_THROW(SceneStore("", 1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace bathyray

namespace bathyray {
namespace {

using ::bathyray::testing::HeaderOnlyPng;

TEST(SceneStoreAdmissionTest, SceneOverTheBudgetIsRefusedFromItsHeaderBeforeParsing) {
  SceneStore store("", 4, 4ull << 30);
  v1::SceneDescription scene;
  scene.mutable_terrain()->mutable_file()->set_name("big.png");
  scene.mutable_terrain()->mutable_file()->set_content(HeaderOnlyPng(10000, 10000));
  scene.mutable_terrain()->mutable_file()->set_sidecar_content("cell_size_m: 1\nelevation_scale_m: 0.01\n");
  try {
    store.Load(scene);
    ADD_FAILURE() << "a 10000 x 10000 heightmap was admitted into 4 GiB";
  } catch (const SceneStoreFull& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("big.png: 10000 x 10000 cells need about ", 0), 0u) << message;
    EXPECT_NE(message.find(" GiB to build; the scene budget is 4.0 GiB (--scene-cache-mb)"), std::string::npos)
        << message;
  }
  EXPECT_EQ(store.bytes_reserved(), 0u);
  EXPECT_EQ(store.size(), 0u);
}

TEST(SceneStoreAdmissionTest, ReservationsAndHeldScenesShareTheBudget) {
  const uint64_t budget = 64ull << 20;
  SceneStore store("", 8, budget);
  SceneStore::Reservation first = store.Reserve(budget / 2, "upload A");
  SceneStore::Reservation second = store.Reserve(budget / 4, "upload B");
  EXPECT_EQ(store.bytes_reserved(), budget / 4 * 3);
  try {
    store.Reserve(budget / 2, "upload C needs about 32.0 MiB to assemble");
    ADD_FAILURE() << "reservations added up past the budget";
  } catch (const SceneStoreFull& e) {
    EXPECT_EQ(std::string(e.what()),
              "upload C needs about 32.0 MiB to assemble, but 48.0 MiB of the scene budget of 64.0 MiB "
              "(--scene-cache-mb) is promised to uploads and builds in progress; try again when they are done");
  }
  first.Release();
  EXPECT_EQ(store.bytes_reserved(), budget / 4);
  SceneStore::Reservation third = store.Reserve(budget / 2, "upload C");
  // A moved reservation is returned once.
  SceneStore::Reservation moved = std::move(third);
  EXPECT_EQ(store.bytes_reserved(), budget / 4 * 3);
  moved = SceneStore::Reservation();
  second.Release();
  EXPECT_EQ(store.bytes_reserved(), 0u);
  EXPECT_THROW(store.Reserve(budget + 1, "too big"), SceneStoreFull);
}

TEST(SceneStoreAdmissionTest, ReservationEvictsHeldScenesButNotOtherReservations) {
  SceneStore store("", 8, 64ull << 20);
  const std::string held = store.Load(Flat(12.0, 33))->id();
  ASSERT_GT(store.bytes_held(), 0u);
  EvictionLog log;
  log.Attach(&store);
  SceneStore::Reservation upload = store.Reserve(store.max_bytes() - store.bytes_held() / 2, "upload");
  EXPECT_EQ(log.ids, std::vector<std::string>{held});
  EXPECT_EQ(store.bytes_held(), 0u);
  EXPECT_THROW(store.Load(Flat(13.0, 33)), SceneStoreFull) << "the upload holds the room";
  upload.Release();
  EXPECT_NE(store.Load(Flat(13.0, 33)), nullptr);
  EXPECT_EQ(store.bytes_reserved(), 0u) << "the build's reservation became the held scene";
}

TEST(SceneStoreAdmissionTest, CameraContextsAreCountedInTheHeldScene) {
  SceneStoreOptions options;
  options.camera_contexts = 2;
  SceneStore with_camera("", 8, 1ull << 30, options);
  SceneStore without("", 8, 1ull << 30);
  const auto scene = with_camera.Load(Flat(12.0, 33));
  without.Load(Flat(12.0, 33));
  EXPECT_EQ(without.bytes_held(), scene->memory_bytes());
  EXPECT_GT(with_camera.bytes_held(), scene->memory_bytes());
}

TEST(SceneStoreAdmissionTest, CeilingRefusesWhatTheProcessCannotHold) {
  const MemoryCeiling ceiling(ReadProcessMemoryInUse().resident_bytes + (1u << 20));
  SceneStoreOptions options;
  options.ceiling = &ceiling;
  SceneStore store("", 8, 1ull << 30, options);
  try {
    store.Reserve(64u << 20, "upload needs about 64.0 MiB");
    ADD_FAILURE() << "the ceiling admitted 64 MiB with 1 MiB to spare";
  } catch (const SceneStoreFull& e) {
    EXPECT_NE(std::string(e.what()).find("upload needs about 64.0 MiB, but the server uses "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("(--memory-limit-mb)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(store.bytes_reserved(), 0u);
}

}  // namespace
}  // namespace bathyray
