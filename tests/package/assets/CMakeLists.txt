# The asset project of tests/package (step assets): three assets optimized by
# animopt_optimize_assets from an installed animopt (CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.20)
project(animopt_assets_test LANGUAGES CXX)
find_package(animopt 0.1 REQUIRED)
animopt_optimize_assets(TARGET game_assets
  SOURCES assets/walker.glb assets/hero.gltf "assets/side kick.gltf"
  OUTPUT_DIR optimized
  OPTIONS --preset game)
