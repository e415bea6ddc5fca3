// The windowed exchange's loop with AVX2: window_loop.hpp over window_lanes_avx2.hpp,
// compiled with -mavx2 (src/CMakeLists.txt).
#define VIPRO_LANES_HEADER "window_lanes_avx2.hpp"
#define VIPRO_LANES Avx2Lanes
#define VIPRO_EXCHANGE window_exchange_avx2
#define VIPRO_JITTER window_jitter_avx2
#include "window_isa.inc"
