#pragma once
// A scene file's text, read as the loader reads it (scene::load_file), for the callers that keep the
// text to parse it again with other overrides (vipro sweep's models).

#include <filesystem>
#include <string>

namespace vipro::scene {

// InputError for a folder, anything but a regular file (a FIFO, /dev/zero), a file that cannot be
// read, or one above 64 MiB (read to the bound and no further, so a file that grows is refused too)
std::string read_scene_text(const std::filesystem::path& path);

}  // namespace vipro::scene
