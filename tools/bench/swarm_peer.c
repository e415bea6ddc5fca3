/* The yardstick for the moving disk swarm (bench_swarm.cpp): what a plain C program does for the
 * same semantic work as `vipro run` on a scene of topology "disk" without physics. Every step:
 *   - the positions p = scale * x of the step whose messages land now (k - d; x(0) before that),
 *   - a counting sort of the agents into a uniform grid of range-wide cells,
 *   - for each agent, the squared distances to the agents of its 9 cells, and for those in range
 *     the delayed sum  a * sum_j (x_j(k - d) - x_i(k)),
 *   - the new row, and the spread of it (what a run's metrics need every step).
 * Allocation and the draw of x(0) happen inside the call, as a process would do them.
 * Plain C on purpose: no library, no cleverness beyond what any C programmer would write. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t splitmix(uint64_t* s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/* x: 2 rows of n (x then y); the grid of the positions of `x` goes to order/start */
static void sort_into_cells(const double* x, int n, double scale, double range, int* cell_of, int* start, int* order,
                            int* cols, int* rows, double* lo_x, double* lo_y, int max_cells) {
  double ax = x[0], bx = x[0], ay = x[n], by = x[n];
  for (int i = 1; i < n; ++i) {
    ax = x[i] < ax ? x[i] : ax, bx = x[i] > bx ? x[i] : bx;
    ay = x[n + i] < ay ? x[n + i] : ay, by = x[n + i] > by ? x[n + i] : by;
  }
  *lo_x = ax * scale, *lo_y = ay * scale;
  int c = (int)((bx - ax) * scale / range) + 1, r = (int)((by - ay) * scale / range) + 1;
  if ((int64_t)c * r > max_cells) r = max_cells / c; /* never for a swarm that stays spread */
  *cols = c, *rows = r;
  memset(start, 0, sizeof(int) * ((size_t)c * r + 1));
  for (int i = 0; i < n; ++i) {
    int cx = (int)((x[i] * scale - *lo_x) / range), cy = (int)((x[n + i] * scale - *lo_y) / range);
    if (cy >= r) cy = r - 1;
    cell_of[i] = cy * c + cx;
    ++start[cell_of[i] + 1];
  }
  for (int q = 0; q < c * r; ++q) start[q + 1] += start[q];
  for (int i = 0; i < n; ++i) order[start[cell_of[i]]++] = i; /* start[q] is now cell q's end */
  for (int q = c * r; q > 0; --q) start[q] = start[q - 1];
  start[0] = 0;
}

/* returns the final spread (max - min of the first coordinate), so the work cannot be dropped */
double swarm_peer_run(int n, int steps, int delay, double gain, double scale, double range, double low, double high,
                      uint64_t seed) {
  const int slots = delay + 1;
  const size_t row = 2 * (size_t)n;
  double* x0 = malloc(sizeof(double) * row);
  double* hist = malloc(sizeof(double) * row * (size_t)slots);
  int* cell_of = malloc(sizeof(int) * (size_t)n);
  int* order = malloc(sizeof(int) * (size_t)n);
  const int max_cells = 4 * n + 16;
  int* start = malloc(sizeof(int) * ((size_t)max_cells + 1));
  double* px = malloc(sizeof(double) * (size_t)n); /* positions in cell order, for locality */
  double* py = malloc(sizeof(double) * (size_t)n);
  double* sum = malloc(sizeof(double) * row); /* the delayed sums, apart: x(k+1) overwrites x(k-d) */
  for (size_t i = 0; i < row; ++i) x0[i] = low + (high - low) * (double)(splitmix(&seed) >> 11) * 0x1.0p-53;
  memcpy(hist, x0, sizeof(double) * row);
  const double r2 = range * range;
  double spread = 0.0;
  for (int k = 0; k < steps; ++k) {
    const double* cur = hist + (size_t)(k % slots) * row;
    const double* del = k < delay ? x0 : hist + (size_t)((k - delay) % slots) * row;
    double* out = hist + (size_t)((k + 1) % slots) * row;
    int cols, rows;
    double lo_x, lo_y;
    sort_into_cells(del, n, scale, range, cell_of, start, order, &cols, &rows, &lo_x, &lo_y, max_cells);
    for (int s = 0; s < n; ++s) px[s] = del[order[s]] * scale, py[s] = del[n + order[s]] * scale;
    for (int s = 0; s < n; ++s) {
      const int i = order[s], cx = cell_of[i] % cols, cy = cell_of[i] / cols;
      const int ax = cx > 0 ? cx - 1 : 0, bx = cx + 1 < cols ? cx + 1 : cols - 1;
      const double xi = cur[i], yi = cur[n + i], pxi = px[s], pyi = py[s];
      double sx = 0.0, sy = 0.0;
      for (int gy = cy > 0 ? cy - 1 : 0; gy <= cy + 1 && gy < rows; ++gy) {
        for (int t = start[gy * cols + ax]; t < start[gy * cols + bx + 1]; ++t) {
          const double dx = px[t] - pxi, dy = py[t] - pyi;
          if (t == s || dx * dx + dy * dy > r2) continue;
          const int j = order[t];
          sx += del[j] - xi, sy += del[n + j] - yi;
        }
      }
      sum[i] = sx, sum[n + i] = sy;
    }
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < row; ++i) {
      out[i] = cur[i] + gain * sum[i];
      if (i < (size_t)n) lo = out[i] < lo ? out[i] : lo, hi = out[i] > hi ? out[i] : hi;
    }
    spread = hi - lo;
  }
  free(x0), free(hist), free(cell_of), free(order), free(start), free(px), free(py), free(sum);
  return spread;
}
