#pragma once
// The process's signal handling, in one place, set up by main and by the commands that poll it
// (never by a library object's constructor). The rules a user sees are docs/outputs.md,
// "Interrupts".
//   SIGXFSZ          ignored, by main: a file over `ulimit -f` fails its write with EFBIG and a
//                    message naming it, instead of killing the process
//   SIGINT, SIGTERM  caught from main's start (catch_stop_signals), so that an early signal is not
//                    lost to the default action, and turned into one flag, which is also the
//                    libraries' stop check (vipro/core/stop.hpp: a random graph, a scene loaded,
//                    the ffmpeg pipe, the figures ask it and throw Stopped). `vipro run` polls it
//                    each step and once more before its outputs are swapped into place; `vipro
//                    sweep` stops taking runs and keeps the rows finished in order. `vipro check`
//                    and `vipro analyze`, which write nothing until they are done, end at once with
//                    exit 130 (exit_on_stop_signals) until they write, and then catch it again.
// (SIGPIPE from a dead ffmpeg is blocked on the encoder's own thread, src/render/encode.cpp; ffmpeg
// runs in its own process group, so a terminal's Ctrl-C reaches vipro alone, src/render/ffmpeg_pipe.hpp.)

namespace vipro::app {

void install_signal_handlers();  // main, once
void catch_stop_signals();       // main, at once (run and sweep poll the flag); check and analyze before writing
bool interrupted();              // SIGINT or SIGTERM arrived since catch_stop_signals
void exit_on_stop_signals();     // check and analyze: SIGINT or SIGTERM print "interrupted" and exit 130

}  // namespace vipro::app
