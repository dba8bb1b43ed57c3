// Walking a glTF document's index references, for the writer and the size and Draco
// passes. Each walker calls f(value) with the JSON value that holds the index, so
// that the writer can renumber it in place; J is Json or const Json.
#pragma once

#include <algorithm>
#include <cstdint>

#include "gltf/document_impl.h"

namespace animopt::gltf {

// A non-negative integer index, or -1 (absent, negative, not an integer).
inline int asIndex(const Json& value) {
  if (value.is_number_unsigned()) return int(std::min<uint64_t>(value.get<uint64_t>(), INT32_MAX));
  if (value.is_number_integer() && value.get<int64_t>() >= 0) return int(std::min<int64_t>(value.get<int64_t>(), INT32_MAX));
  return -1;
}

// object[key] as an unsigned integer, 0 when absent or not one.
inline uint64_t unsignedField(const Json& object, const char* key) {
  auto it = object.is_object() ? object.find(key) : object.end();
  return it != object.end() && it->is_number_unsigned() ? it->get<uint64_t>() : 0;
}

// Accessor references of mesh primitives: attributes, indices, morph targets.
template <class J, class F>
void forEachPrimitiveAccessorRef(J& primitive, F&& f) {
  if (!primitive.is_object()) return;
  if (auto a = primitive.find("attributes"); a != primitive.end() && a->is_object())
    for (auto& [key, value] : a->items()) f(value);
  if (auto i = primitive.find("indices"); i != primitive.end()) f(*i);
  if (auto t = primitive.find("targets"); t != primitive.end() && t->is_array())
    for (auto& target : *t)
      if (target.is_object())
        for (auto& [key, value] : target.items()) f(value);
}

// Every mesh primitive of the document: f(primitive).
template <class J, class F>
void forEachPrimitive(J& root, F&& f) {
  auto meshes = root.find("meshes");
  if (meshes == root.end() || !meshes->is_array()) return;
  for (auto& mesh : *meshes) {
    if (!mesh.is_object()) continue;
    auto primitives = mesh.find("primitives");
    if (primitives == mesh.end() || !primitives->is_array()) continue;
    for (auto& primitive : *primitives) f(primitive);
  }
}

// Every known non-animation accessor reference: primitives, skins' inverse bind
// matrices, EXT_mesh_gpu_instancing attributes.
template <class J, class F>
void forEachMeshAccessorRef(J& root, F&& f) {
  forEachPrimitive(root, [&](auto& primitive) { forEachPrimitiveAccessorRef(primitive, f); });
  if (auto skins = root.find("skins"); skins != root.end() && skins->is_array())
    for (auto& skin : *skins)
      if (skin.is_object())
        if (auto ibm = skin.find("inverseBindMatrices"); ibm != skin.end()) f(*ibm);
  if (auto nodes = root.find("nodes"); nodes != root.end() && nodes->is_array())
    for (auto& node : *nodes) {
      if (!node.is_object()) continue;
      auto extensions = node.find("extensions");
      if (extensions == node.end() || !extensions->is_object()) continue;
      auto inst = extensions->find("EXT_mesh_gpu_instancing");
      if (inst == extensions->end() || !inst->is_object()) continue;
      auto attributes = inst->find("attributes");
      if (attributes != inst->end() && attributes->is_object())
        for (auto& [key, value] : attributes->items()) f(value);
    }
}

// Every animation sampler's input and output accessor references: f(value).
template <class J, class F>
void forEachSamplerAccessorRef(J& root, F&& f) {
  auto animations = root.find("animations");
  if (animations == root.end() || !animations->is_array()) return;
  for (auto& animation : *animations) {
    if (!animation.is_object()) continue;
    auto samplers = animation.find("samplers");
    if (samplers == animation.end() || !samplers->is_array()) continue;
    for (auto& sampler : *samplers)
      if (sampler.is_object())
        for (const char* key : {"input", "output"})
          if (auto it = sampler.find(key); it != sampler.end()) f(*it);
  }
}

// The KHR_draco_mesh_compression object of a primitive, or nullptr.
template <class J>
J* dracoExtensionOf(J& primitive) {
  if (!primitive.is_object()) return nullptr;
  auto extensions = primitive.find("extensions");
  if (extensions == primitive.end() || !extensions->is_object()) return nullptr;
  auto draco = extensions->find("KHR_draco_mesh_compression");
  return draco != extensions->end() && draco->is_object() ? &*draco : nullptr;
}

// bufferView references other than accessors': images, Draco primitives.
template <class J, class F>
void forEachOtherBufferViewRef(J& root, F&& f) {
  if (auto images = root.find("images"); images != root.end() && images->is_array())
    for (auto& image : *images)
      if (image.is_object())
        if (auto bv = image.find("bufferView"); bv != image.end()) f(*bv);
  forEachPrimitive(root, [&](auto& primitive) {
    if (auto* draco = dracoExtensionOf(primitive))
      if (auto bv = draco->find("bufferView"); bv != draco->end()) f(*bv);
  });
}

// An accessor's bufferView references: its own and its sparse parts'.
template <class J, class F>
void forEachAccessorBufferViewRef(J& accessor, F&& f) {
  if (!accessor.is_object()) return;
  if (auto bv = accessor.find("bufferView"); bv != accessor.end()) f(*bv);
  if (auto sparse = accessor.find("sparse"); sparse != accessor.end() && sparse->is_object()) {
    for (const char* part : {"indices", "values"})
      if (auto p = sparse->find(part); p != sparse->end() && p->is_object())
        if (auto bv = p->find("bufferView"); bv != p->end()) f(*bv);
  }
}

}  // namespace animopt::gltf
