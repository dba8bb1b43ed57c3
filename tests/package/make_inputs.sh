# Sourced by the tests of this folder: make_gltf_with_image TOOL SAMPLES DIR NAME
# writes DIR/NAME.gltf with its buffer in DIR/NAME.bin and a texture image in
# DIR/tex/NAME.png (a .gltf that reads two more files), from samples/walker.glb.
make_gltf_with_image() {
  local tool="$1" samples="$2" dir="$3" name="$4"
  mkdir -p "$dir/tex"
  "$tool" copy "$samples/walker.glb" "$dir/$name.gltf" > /dev/null || return 1
  printf '%s' 'iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAIAAAD91JpzAAAAE0lEQVR4nGP4z8Dw//9/MGb4DwA31gf5ZWR3LQAAAABJRU5ErkJggg==' |
    base64 -d > "$dir/tex/$name.png"
  local uri="${name// /%20}"
  sed -i "s|\"materials\" *: *\[|\"images\":[{\"uri\":\"tex/$uri.png\"}],\"textures\":[{\"source\":0}],&|; s|\"pbrMetallicRoughness\" *: *{|&\"baseColorTexture\":{\"index\":0},|" "$dir/$name.gltf"
  grep -q '"baseColorTexture"' "$dir/$name.gltf" && grep -q "\"uri\" *: *\"$uri.bin\"" "$dir/$name.gltf"
}
