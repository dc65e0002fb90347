# Sourced by scripts/sanitize.sh and scripts/fuzz.sh: lamina_mesa_driver prints the path of
# Mesa's software driver (llvmpipe, in libgl1-mesa-dri's swrast_dri.so), which they preload so
# that it is never unloaded before LeakSanitizer looks (see Testing/Sanitizers/lsan.supp).
lamina_mesa_driver() {
  local path
  path="$(dpkg -L libgl1-mesa-dri 2>/dev/null | grep '/swrast_dri\.so$' | head -n 1)"
  if [ -z "$path" ] || [ ! -f "$path" ]; then
    echo "mesa-driver: libgl1-mesa-dri's swrast_dri.so not found (scripts/setup.sh installs it)" >&2
    return 1
  fi
  echo "$path"
}
