// embeddedModel (animopt/gltf/embed.h): a document as one JSON object with its GLB
// and its images beside it as data URIs, missing ones grey with a warning.
#include <gtest/gtest.h>

#include "animopt/gltf/embed.h"
#include "gltf_builder.h"

namespace animopt::gltf::testing {
namespace {

TEST(EmbeddedModel, ImagesBesideTheFileBecomeDataUris) {
  TempDir dir;
  GltfBuilder b = basicDocument();
  b.push("images", {{"uri", "tex%20a.png"}});
  b.push("images", {{"uri", "missing.png"}});
  b.push("images", {{"uri", "../up.png"}});
  writeFile(dir.file("tex a.png"), {0x89, 'P', 'N'});
  writeFile(dir.file("m.gltf"), b.gltf());
  Result<Document> doc = loadFile(dir.file("m.gltf"));
  ASSERT_LOADS(doc);
  Result<EmbeddedModel> model = embeddedModel(doc.value(), "original");
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_FALSE(model->draco);
  ASSERT_EQ(model->warnings.size(), 2u);
  EXPECT_EQ(model->warnings[0], "original m.gltf: image 1 'missing.png': not found; shown grey");
  EXPECT_EQ(model->warnings[1], "original m.gltf: image 2 '../up.png': outside the file's folder; shown grey");
  const std::string& json = model->json;
  EXPECT_EQ(json.rfind("{\"animation_bytes\":", 0), 0u);  // keys sorted
  EXPECT_NE(json.find("\"tex%20a.png\":\"data:image/png;base64,iVBO\""), std::string::npos);  // 89 50 4E
  EXPECT_NE(json.find("\"file\":\"m.gltf\""), std::string::npos);
  EXPECT_NE(json.find("\"label\":\"original\""), std::string::npos);
  EXPECT_EQ(json.find(dir.path()), std::string::npos);  // no folder
}

TEST(EmbeddedModel, JsonStringsAreAsciiEscaped) {
  EXPECT_EQ(jsonString("a\"b"), "\"a\\\"b\"");
  EXPECT_EQ(jsonString("\xc3\xa9"), "\"\\u00e9\"");  // U+00E9
  EXPECT_EQ(jsonString("\xff"), "\"\\ufffd\"");      // not UTF-8
}

}  // namespace
}  // namespace animopt::gltf::testing
