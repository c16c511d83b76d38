#pragma once
// mode13/data.hpp — where mode13's run-time files are: the OBJ meshes and their materials,
// the palettes and the scene files of assets/, installed as share/mode13.
//
// CONVENTIONS
//   data_dir() looks, in this order, in: $MODE13_DATA_DIR; the folder the build gave the
//   program — the installed share/mode13 for a program built against the installed package
//   (the CMake package sets it on mode13::load; pkg-config's Cflags carry it), or the build
//   tree's share/mode13 for one built inside mode13's own build; then ../share/mode13 and
//   share/mode13 beside the running executable. The first that is a folder wins; none is a
//   LoadError naming every place looked at. The same folder is `mode13_DATA_DIR` in the
//   CMake package and `pkgdatadir` in mode13.pc.
#include <string>
#include <string_view>

namespace mode13 {

// The folder `configured` names (may be empty), else the others above.
std::string find_data_dir(const char* configured);

// `name` (e.g. "colour_cube.obj", "palettes/default.toml") inside find_data_dir's folder;
// LoadError when there is no such file there.
std::string find_data_path(const char* configured, std::string_view name);

// The build's folder: MODE13_DATA_DIR, a string literal (the CMake package), or
// MODE13_DATA_DIR_PATH, a path as bare words (pkg-config, whose flags cannot carry quotes
// through a shell); none outside a build that sets them.
#if defined(MODE13_DATA_DIR)
constexpr const char* kConfiguredDataDir = MODE13_DATA_DIR;
#elif defined(MODE13_DATA_DIR_PATH)
// The words are macro-expanded on the way: the GNU dialects' own `linux`, `unix` and `i386`
// (a Debian path holds x86_64-linux-gnu) are set aside meanwhile.
#define MODE13_STRINGIFY_PATH(...) #__VA_ARGS__
#define MODE13_EXPAND_PATH(...) MODE13_STRINGIFY_PATH(__VA_ARGS__)
#pragma push_macro("linux")
#pragma push_macro("unix")
#pragma push_macro("i386")
#undef linux
#undef unix
#undef i386
constexpr const char* kConfiguredDataDir = MODE13_EXPAND_PATH(MODE13_DATA_DIR_PATH);
#pragma pop_macro("i386")
#pragma pop_macro("unix")
#pragma pop_macro("linux")
#else
constexpr const char* kConfiguredDataDir = "";
#endif

static inline std::string data_dir() { return find_data_dir(kConfiguredDataDir); }
static inline std::string data_path(std::string_view name) {
  return find_data_path(kConfiguredDataDir, name);
}

}  // namespace mode13
