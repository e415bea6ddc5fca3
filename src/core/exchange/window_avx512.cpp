// The windowed exchange's loop with AVX-512 F+DQ+CD: window_loop.hpp over window_lanes_avx512.hpp,
// compiled with -mavx512f -mavx512dq -mavx512cd (src/CMakeLists.txt).
#define VIPRO_LANES_HEADER "window_lanes_avx512.hpp"
#define VIPRO_LANES Avx512Lanes
#define VIPRO_EXCHANGE window_exchange_avx512
#define VIPRO_JITTER window_jitter_avx512
#include "window_isa.inc"
