#pragma once
#include <cmath>
#include <cstdint>
#include <random>

namespace pls4d::synth {

// Deterministic random numbers. std::mt19937_64 is specified bit-exactly by the standard, the
// std:: distributions are not, so uniform and normal draws are written here.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  bool bernoulli(double p) { return uniform() < p; }
  // Box-Muller.
  double normal(double mean = 0.0, double sigma = 1.0) {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return mean + sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  // Number of events of a Poisson process with the given mean (Knuth's method, small means).
  int poisson(double mean);

 private:
  std::mt19937_64 engine_;
};

// Stateless per-ray randomness: the same (seed, frame, ray, stream) always gives the same draw,
// whatever thread casts the ray (splitmix64 finaliser).
inline std::uint64_t hash64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
inline double hashUniform(std::uint64_t key) { return static_cast<double>(hash64(key) >> 11) * 0x1.0p-53; }
inline double hashNormal(std::uint64_t key) {
  const double u1 = 1.0 - hashUniform(key);
  const double u2 = hashUniform(key ^ 0x5851F42D4C957F2Dull);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace pls4d::synth
