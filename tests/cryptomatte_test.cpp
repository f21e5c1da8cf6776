// Cryptomatte (io/cryptomatte.h) against the specification's own examples
// (Psyop/Cryptomatte, specification/cryptomatte_specification: the manifest
// {"bunny":"13851a76", "default":"42c9679f"}, {"bunny_porcelain_mat":"b24b26d4"}; the
// specification's layer keys (d593dd7) are arbitrary examples: ours is the suggested "hash
// of the type name", 3ae39a5 = MurmurHash3_32("CryptoObject") = 3ae39a58, cut to 7 digits),
// and the ID passes a render writes.
#include <io/cryptomatte.h>

#include <raster/framebuffer.h>
#include <scene/render.h>
#include <scene/scene_file.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

namespace ffraster {
namespace {

TEST(Cryptomatte, HashesTheSpecificationsExampleNames) {
  EXPECT_EQ(cryptomatteHexId("bunny"), "13851a76");
  EXPECT_EQ(cryptomatteHexId("default"), "42c9679f");
  EXPECT_EQ(cryptomatteHexId("bunny_porcelain_mat"), "b24b26d4");
}

TEST(Cryptomatte, ObjectLayerKeyAndAttributesAsTheSpecificationNamesThem) {
  const CryptomatteLayer layer = cryptoObjectLayer({"bunny", "default"});
  EXPECT_EQ(layer.key, "3ae39a5");
  EXPECT_EQ(layer.attributes.at("cryptomatte/3ae39a5/name"), "CryptoObject");
  EXPECT_EQ(layer.attributes.at("cryptomatte/3ae39a5/hash"), "MurmurHash3_32");
  EXPECT_EQ(layer.attributes.at("cryptomatte/3ae39a5/conversion"), "uint32_to_float32");
  EXPECT_EQ(nlohmann::json::parse(layer.attributes.at("cryptomatte/3ae39a5/manifest")),
            nlohmann::json::parse(R"({"bunny":"13851a76", "default":"42c9679f"})"));
  ASSERT_EQ(layer.object_ids.size(), 2u);
}

TEST(Cryptomatte, FloatIdsAreNeverNanInfOrDenormal) {
  for (std::uint32_t hash : {0u, 0x007fffffu, 0x7f800000u, 0x7fffffffu, 0xff800001u, 0x80000000u}) {
    const float id = cryptomatteHashToFloat(hash);
    EXPECT_TRUE(std::isnormal(id)) << std::hex << hash;
  }
}

// Three objects, two overlapping: every covered pixel has its object's id + 1 and a
// primitive index inside its object's triangle range; the background has 0.
TEST(IdPasses, ObjectAndPrimitiveIdsPerPixel) {
  const Scene scene = parseScene(R"({"image": {"width": 96, "height": 64},
    "objects": [{"shape": "torus", "segments": [8, 16]},
                {"shape": "plane", "segments": [2, 3], "transform": [{"translate": [-2, -1, -0.5]}, {"scale": [4, 4, 1]}]},
                {"shape": "torus", "segments": [6, 6], "major_radius": 0.3, "minor_radius": 0.1,
                 "transform": [{"translate": [0, 0, 0.8]}]}]})");
  const PreparedScene prepared(scene);
  RenderOptions options;
  options.aovs = true;
  const Framebuffer framebuffer = prepared.render(options);
  const AovBuffers& aovs = framebuffer.aovs();
  std::set<std::uint32_t> objects_seen;
  std::set<std::uint32_t> primitives_of_plane;
  for (std::size_t i = 0; i < aovs.object_id.size(); ++i) {
    const std::uint32_t id = aovs.object_id[i];
    const bool covered = aovs.eye_position[i] != glm::vec3(0.0f);
    EXPECT_EQ(id != 0, covered) << i;
    if (id == 0) {
      EXPECT_EQ(aovs.primitive_id[i], 0u);
      continue;
    }
    objects_seen.insert(id);
    ASSERT_LE(id, 3u);
    EXPECT_LT(aovs.primitive_id[i], prepared.geometry(id - 1).triangleCount()) << i;
    if (id == 2) primitives_of_plane.insert(aovs.primitive_id[i]);
  }
  EXPECT_EQ(objects_seen, (std::set<std::uint32_t>{1, 2, 3}));
  EXPECT_GT(primitives_of_plane.size(), 6u);  // most of the plane's 12 triangles show
  // The same render without AOVs has the same colours (the ID path changes no pixel).
  EXPECT_EQ(prepared.render().color(), framebuffer.color());
}

}  // namespace
}  // namespace ffraster
