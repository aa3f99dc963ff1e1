#include "render_server/scene/scene_bundle.h"

#include <gmock/gmock.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "tests/render_server/test_scenes.h"

namespace bathyray {
namespace {

using ::bathyray::testing::BoxOff;
using ::bathyray::testing::FlatSeabedAsc;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A small scene (5 x 5 grid and a box) so 1-byte chunks stay cheap.
v1::SceneDescription SmallScene() {
  v1::SceneDescription scene;
  scene.set_name("small");
  scene.mutable_terrain()->mutable_file()->set_name("small.asc");
  scene.mutable_terrain()->mutable_file()->set_content(FlatSeabedAsc(30.0, 5, 4.0));
  scene.mutable_terrain()->set_material("mud");
  v1::SceneObject* box = scene.add_objects();
  box->set_id(7);
  box->set_name("box");
  box->mutable_mesh()->set_name("box.off");
  box->mutable_mesh()->set_content(BoxOff(1.0, 2.0, 0.5));
  *box->mutable_pose_ned() = MakePoseProto({8.0, 8.0, 30.0}, RollPitchYaw{0.0, 0.0, 0.3});
  return scene;
}

v1::SceneUploadChunk MakeChunk(const std::string& id, uint64_t total, uint64_t offset,
                               const std::string& data) {
  v1::SceneUploadChunk chunk;
  chunk.set_scene_id(id);
  chunk.set_total_bytes(total);
  chunk.set_offset(offset);
  chunk.set_data(data);
  return chunk;
}

const std::string kId(64, 'a');

TEST(SceneBundleTest, RoundTripGivesTheSameSceneForEveryChunkSize) {
  const v1::SceneDescription scene = SmallScene();
  const std::string id = ComputeSceneId(scene);
  const size_t bundle_bytes = scene.ByteSizeLong();
  ASSERT_GT(bundle_bytes, 200u);
  for (size_t chunk_bytes : {size_t{1}, size_t{7}, size_t{64}, bundle_bytes - 1, bundle_bytes,
                             bundle_bytes + 1, size_t{1} << 20}) {
    SCOPED_TRACE("chunk_bytes " + std::to_string(chunk_bytes));
    const std::vector<v1::SceneUploadChunk> chunks = ChunkSceneBundle(scene, id, chunk_bytes);
    ASSERT_EQ(chunks.size(), (bundle_bytes + chunk_bytes - 1) / chunk_bytes);
    SceneBundleAssembler assembler(bundle_bytes);
    uint64_t expected_offset = 0;
    for (size_t i = 0; i < chunks.size(); ++i) {
      const v1::SceneUploadChunk& chunk = chunks[i];
      EXPECT_EQ(chunk.scene_id(), id);
      EXPECT_EQ(chunk.total_bytes(), bundle_bytes);
      EXPECT_EQ(chunk.offset(), expected_offset);
      EXPECT_LE(chunk.data().size(), chunk_bytes);
      expected_offset += chunk.data().size();
      EXPECT_EQ(assembler.Add(chunk), i + 1 == chunks.size());
      EXPECT_EQ(assembler.bytes_received(), expected_offset);
    }
    EXPECT_EQ(expected_offset, bundle_bytes);
    EXPECT_TRUE(assembler.complete());
    EXPECT_EQ(assembler.scene_id(), id);
    const v1::SceneDescription assembled = assembler.Finish();
    EXPECT_EQ(ComputeSceneId(assembled), id);
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(assembled, scene));
  }
}

TEST(SceneBundleTest, ChunkingRefusesFilesWithoutContent) {
  v1::SceneDescription by_name = SmallScene();
  by_name.mutable_terrain()->mutable_file()->clear_content();
  EXPECT_THAT([&] { ChunkSceneBundle(by_name, kId); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("scene.terrain.file 'small.asc' has no content")));

  v1::SceneDescription mesh_by_name = SmallScene();
  mesh_by_name.mutable_objects(0)->mutable_mesh()->clear_content();
  EXPECT_THAT([&] { ChunkSceneBundle(mesh_by_name, kId); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("scene.objects[0].mesh 'box.off' has no content")));

  v1::SceneDescription png = SmallScene();
  png.mutable_terrain()->mutable_file()->set_name("height.png");
  EXPECT_THAT([&] { ChunkSceneBundle(png, kId); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("scene.terrain.file.sidecar_content of 'height.png'")));

  v1::SceneDescription unnamed = SmallScene();
  unnamed.mutable_objects(0)->mutable_mesh()->clear_name();
  EXPECT_THAT(
      [&] { ChunkSceneBundle(unnamed, kId); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("scene.objects[0].mesh.name must be set")));
}

TEST(SceneBundleTest, ChunkingRefusesBadIdAndZeroChunkSize) {
  const v1::SceneDescription scene = SmallScene();
  EXPECT_THAT(
      [&] { ChunkSceneBundle(scene, "abc"); },
      ThrowsMessage<std::invalid_argument>(HasSubstr("scene_id 'abc' is not 64 lower-case hex")));
  EXPECT_THAT([&] { ChunkSceneBundle(scene, ComputeSceneId(scene), 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("chunk_bytes")));
}

TEST(SceneBundleTest, SceneIdMustBe64LowerCaseHex) {
  EXPECT_TRUE(IsSceneId(std::string(64, '0')));
  EXPECT_TRUE(IsSceneId(ComputeSceneId(SmallScene())));
  EXPECT_FALSE(IsSceneId(std::string(63, 'a')));
  EXPECT_FALSE(IsSceneId(std::string(65, 'a')));
  EXPECT_FALSE(IsSceneId(std::string(64, 'A')));
  EXPECT_FALSE(IsSceneId(std::string(63, 'a') + "g"));
  for (const std::string& bad : {std::string(64, 'F'), std::string("short"), std::string()}) {
    SceneBundleAssembler assembler(100);
    EXPECT_THAT([&] { assembler.Add(MakeChunk(bad, 10, 0, "x")); },
                ThrowsMessage<SceneInputError>(
                    HasSubstr("scene_upload.scene_id '" + bad + "' is not 64 lower-case hex")));
  }
}

TEST(SceneBundleTest, FirstChunkChecks) {
  {
    SceneBundleAssembler assembler(100);
    EXPECT_THAT(
        [&] { assembler.Add(MakeChunk(kId, 0, 0, "")); },
        ThrowsMessage<SceneInputError>(HasSubstr("scene_upload.total_bytes 0 (empty bundle)")));
  }
  {
    SceneBundleAssembler assembler(100);
    EXPECT_THAT([&] { assembler.Add(MakeChunk(kId, 10, 5, "abcde")); },
                ThrowsMessage<SceneInputError>(HasSubstr("scene_upload.offset 5 != 0 expected")));
  }
  {
    SceneBundleAssembler assembler(100);
    EXPECT_THAT(
        [&] { assembler.Add(MakeChunk(kId, 10, 0, "")); },
        ThrowsMessage<SceneInputError>(HasSubstr("scene_upload.data is empty at offset 0")));
  }
  {
    SceneBundleAssembler assembler(100);
    EXPECT_THAT([&] { assembler.Add(MakeChunk(kId, 3, 0, "abcd")); },
                ThrowsMessage<SceneInputError>(
                    HasSubstr("scene_upload.data of 4 bytes at offset 0 runs past "
                              "total_bytes 3")));
  }
}

TEST(SceneBundleTest, OverTheLimitIsTooLargeAndAtTheLimitIsFine) {
  SceneBundleAssembler over(100);
  try {
    over.Add(MakeChunk(kId, 101, 0, "x"));
    ADD_FAILURE() << "101 bytes accepted under a 100-byte limit";
  } catch (const SceneBundleTooLarge& e) {
    EXPECT_STREQ(e.what(), "scene_upload.total_bytes 101 exceeds the server's limit of 100 bytes");
    const SceneInputError& as_input = e;  // the service may catch either
    EXPECT_NE(std::string(as_input.what()), "");
  }
  EXPECT_EQ(over.bytes_received(), 0u);

  SceneBundleAssembler at(100);
  EXPECT_FALSE(at.Add(MakeChunk(kId, 100, 0, std::string(60, 'x'))));
  EXPECT_TRUE(at.Add(MakeChunk(kId, 100, 60, std::string(40, 'y'))));
}

TEST(SceneBundleTest, LaterChunkChecks) {
  const std::string other_id(64, 'b');
  struct Case {
    v1::SceneUploadChunk second;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {MakeChunk(kId, 200, 100, std::string(10, 'x')), "scene_upload.offset 100 != 64 expected"},
      {MakeChunk(kId, 200, 0, std::string(10, 'x')), "scene_upload.offset 0 != 64 expected"},
      {MakeChunk(other_id, 200, 64, std::string(10, 'x')),
       "scene_upload.scene_id '" + other_id + "' != '" + kId + "'"},
      {MakeChunk(kId, 300, 64, std::string(10, 'x')),
       "scene_upload.total_bytes 300 != 200 announced"},
      {MakeChunk(kId, 200, 64, ""), "scene_upload.data is empty at offset 64"},
      {MakeChunk(kId, 200, 64, std::string(137, 'x')),
       "scene_upload.data of 137 bytes at offset 64 runs past total_bytes 200"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.needle);
    SceneBundleAssembler assembler(1000);
    EXPECT_FALSE(assembler.Add(MakeChunk(kId, 200, 0, std::string(64, 'x'))));
    EXPECT_THAT([&] { assembler.Add(c.second); },
                ThrowsMessage<SceneInputError>(HasSubstr(c.needle)));
    // A refused bundle stays refused: the stream must start a new one.
    EXPECT_THAT([&] { assembler.Add(MakeChunk(kId, 200, 64, std::string(136, 'x'))); },
                ThrowsMessage<SceneInputError>(HasSubstr("refused or finished already")));
  }
}

TEST(SceneBundleTest, ChunkAfterCompleteIsRefused) {
  SceneBundleAssembler assembler(100);
  EXPECT_TRUE(assembler.Add(MakeChunk(kId, 4, 0, "abcd")));
  EXPECT_THAT([&] { assembler.Add(MakeChunk(kId, 4, 4, "e")); },
              ThrowsMessage<SceneInputError>(HasSubstr("scene_upload.offset 4: bundle '" + kId +
                                                       "' is complete already (4 bytes)")));
}

TEST(SceneBundleTest, FinishRefusesIncompleteBundle) {
  SceneBundleAssembler assembler(1000);
  EXPECT_FALSE(assembler.Add(MakeChunk(kId, 200, 0, std::string(64, 'x'))));
  EXPECT_THAT([&] { assembler.Finish(); },
              ThrowsMessage<SceneInputError>(HasSubstr("is incomplete: 64 of 200 bytes received")));
  SceneBundleAssembler empty(1000);
  EXPECT_THAT([&] { empty.Finish(); },
              ThrowsMessage<SceneInputError>(HasSubstr("0 of 0 bytes received")));
}

TEST(SceneBundleTest, FinishRefusesBytesThatDoNotParse) {
  // Field 1 (name), length 16, but only 3 bytes follow.
  const std::string truncated(
      "\x0a\x10"
      "abc",
      5);
  SceneBundleAssembler assembler(1000);
  EXPECT_TRUE(assembler.Add(MakeChunk(kId, truncated.size(), 0, truncated)));
  EXPECT_THAT([&] { assembler.Finish(); },
              ThrowsMessage<SceneInputError>(HasSubstr("scene_upload.data: bundle '" + kId +
                                                       "' (5 bytes) does not parse as a "
                                                       "bathyray.v1.SceneDescription")));
}

// Chunks of a description the client side would refuse to cut (server-side names,
// invalid fields), as a misbehaving client could still send them.
SceneBundleAssembler AssembledRaw(const v1::SceneDescription& scene, const std::string& id) {
  const std::string bytes = scene.SerializeAsString();
  SceneBundleAssembler assembler(bytes.size());
  EXPECT_TRUE(assembler.Add(MakeChunk(id, bytes.size(), 0, bytes)));
  return assembler;
}

TEST(SceneBundleTest, FinishRefusesServerSideFileNames) {
  v1::SceneDescription by_name = SmallScene();
  by_name.mutable_objects(0)->mutable_mesh()->clear_content();
  SceneBundleAssembler assembler = AssembledRaw(by_name, kId);
  EXPECT_THAT([&] { assembler.Finish(); },
              ThrowsMessage<SceneInputError>(
                  HasSubstr("scene.objects[0].mesh 'box.off' has no content (a bundle "
                            "carries file bytes, not server-side names)")));

  v1::SceneDescription png = SmallScene();
  png.mutable_terrain()->mutable_file()->set_name("height.png");
  SceneBundleAssembler png_assembler = AssembledRaw(png, kId);
  EXPECT_THAT([&] { png_assembler.Finish(); },
              ThrowsMessage<SceneInputError>(
                  HasSubstr("scene.terrain.file.sidecar_content of 'height.png' is empty")));
}

TEST(SceneBundleTest, FinishValidatesTheDescription) {
  v1::SceneDescription seabed_id = SmallScene();
  seabed_id.mutable_objects(0)->set_id(0);
  SceneBundleAssembler assembler = AssembledRaw(seabed_id, kId);
  EXPECT_THAT([&] { assembler.Finish(); },
              ThrowsMessage<SceneInputError>(
                  HasSubstr("scene.objects[0].id must be >= 1 (0 is the seabed)")));

  v1::SceneDescription no_terrain = SmallScene();
  no_terrain.clear_terrain();
  SceneBundleAssembler no_terrain_assembler = AssembledRaw(no_terrain, kId);
  EXPECT_THAT([&] { no_terrain_assembler.Finish(); },
              ThrowsMessage<SceneInputError>(HasSubstr("scene.terrain.file.name must be set")));
}

TEST(SceneBundleTest, TamperedByteIsAHashMismatch) {
  const v1::SceneDescription scene = SmallScene();
  const std::string id = ComputeSceneId(scene);
  std::vector<v1::SceneUploadChunk> chunks = ChunkSceneBundle(scene, id, 32);
  // Change the grid's cell size from 4 to 5 inside whichever chunk holds it: the bytes
  // still parse, the content differs.
  bool tampered = false;
  for (v1::SceneUploadChunk& chunk : chunks) {
    const size_t at = chunk.data().find("cellsize 4");
    if (at != std::string::npos) {
      (*chunk.mutable_data())[at + 9] = '5';
      tampered = true;
      break;
    }
  }
  ASSERT_TRUE(tampered) << "no chunk holds 'cellsize 4' whole; pick another chunk size";
  v1::SceneDescription expected_tampered = scene;
  std::string content = scene.terrain().file().content();
  content[content.find("cellsize 4") + 9] = '5';
  expected_tampered.mutable_terrain()->mutable_file()->set_content(content);
  const std::string tampered_id = ComputeSceneId(expected_tampered);
  ASSERT_NE(tampered_id, id);

  SceneBundleAssembler assembler(1 << 20);
  for (const v1::SceneUploadChunk& chunk : chunks) assembler.Add(chunk);
  try {
    assembler.Finish();
    ADD_FAILURE() << "tampered bundle accepted";
  } catch (const SceneHashMismatch& e) {
    EXPECT_EQ(e.expected_id(), id);
    EXPECT_EQ(e.actual_id(), tampered_id);
    EXPECT_EQ(std::string(e.what()), "scene_upload.scene_id '" + id +
                                         "' does not match the scene's content, which hashes "
                                         "to '" +
                                         tampered_id + "'");
  }
}

TEST(SceneBundleTest, WrongAnnouncedIdIsAHashMismatch) {
  const v1::SceneDescription scene = SmallScene();
  SceneBundleAssembler assembler(1 << 20);
  for (const v1::SceneUploadChunk& chunk : ChunkSceneBundle(scene, kId, 100)) assembler.Add(chunk);
  EXPECT_THROW(assembler.Finish(), SceneHashMismatch);
}

TEST(SceneBundleTest, FinishTwiceIsRefused) {
  const v1::SceneDescription scene = SmallScene();
  const std::string id = ComputeSceneId(scene);
  SceneBundleAssembler assembler(1 << 20);
  for (const v1::SceneUploadChunk& chunk : ChunkSceneBundle(scene, id)) assembler.Add(chunk);
  EXPECT_EQ(ComputeSceneId(assembler.Finish()), id);
  EXPECT_THAT([&] { assembler.Finish(); },
              ThrowsMessage<SceneInputError>(HasSubstr("refused or finished already")));
}

}  // namespace
}  // namespace bathyray
