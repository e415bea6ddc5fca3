#pragma once
// The process's signal handling, in one place, set up by main and by the commands that poll it
// (never by a library object's constructor):
//   SIGXFSZ          ignored, by main: a file over `ulimit -f` fails its write with EFBIG and a
//                    message naming it, instead of killing the process
//   SIGINT, SIGTERM  caught from main's start (catch_stop_signals), so that an early signal is not
//                    lost to the default action, and turned into one flag: `vipro run` polls it,
//                    finishes the step in progress and unwinds (its staging folder is removed, the
//                    output folder stays as it was); `vipro sweep` stops taking runs and keeps the
//                    rows finished in order. `vipro check` and `vipro analyze`, which write nothing
//                    until they are done, end at once with exit 130 (exit_on_stop_signals).
// (SIGPIPE from a dead ffmpeg is blocked on the encoder's own thread, src/render/encode.cpp.)

namespace vipro::app {

void install_signal_handlers();  // main, once
void catch_stop_signals();       // main, at once (run and sweep poll the flag)
bool interrupted();              // SIGINT or SIGTERM arrived since catch_stop_signals
void exit_on_stop_signals();     // check and analyze: SIGINT or SIGTERM print "interrupted" and exit 130

}  // namespace vipro::app
