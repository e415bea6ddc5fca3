#pragma once
// Internal to io: the process' umask, read once at start-up, before any thread runs (reading it
// means setting it, so it must not be read while another thread creates files). mkstemps and
// mkdtemp create private entries (0600, 0700); the outputs get what open and mkdir would have
// given instead, a folder shared on a cluster included.
#include <sys/types.h>

namespace vipro::io::detail {

extern const mode_t process_umask;

}  // namespace vipro::io::detail
