// Seeded random streams. One GSL Mersenne Twister per independent stream
// (e.g. per particle), so results do not depend on the order streams are used
// in or on the thread that runs them. Never std::*_distribution: its output
// differs between standard libraries.
#pragma once

#include <gsl/gsl_rng.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rc {

/// splitmix64: decorrelates consecutive seeds before they reach the generator.
inline std::uint64_t mixSeed(std::uint64_t value) {
  value += 0x9e3779b97f4a7c15ULL;
  value = (value ^ (value >> 30)) * 0xbf58476d1ce4e5b9ULL;
  value = (value ^ (value >> 27)) * 0x94d049bb133111ebULL;
  return value ^ (value >> 31);
}

class Rng {
public:
  /// Stream `stream` of run seed `seed`.
  Rng(std::uint64_t seed, std::uint64_t stream) : rng_(gsl_rng_alloc(gsl_rng_mt19937)) {
    gsl_rng_set(rng_, static_cast<unsigned long>(mixSeed(mixSeed(seed) ^ stream) & 0xffffffffUL));
  }
  ~Rng() { gsl_rng_free(rng_); }
  Rng(const Rng &) = delete;
  Rng &operator=(const Rng &) = delete;

  gsl_rng *get() { return rng_; }
  double uniform() { return gsl_rng_uniform(rng_); } ///< [0, 1)
  unsigned long below(unsigned long n) { return gsl_rng_uniform_int(rng_, n); }

  /// The generator's whole state as bytes, and back (same build: checkpoints).
  std::string state() const {
    return {static_cast<const char *>(gsl_rng_state(rng_)), gsl_rng_size(rng_)};
  }
  void setState(const std::string &bytes) {
    if (bytes.size() != gsl_rng_size(rng_))
      throw std::runtime_error("random stream state of the wrong size");
    std::memcpy(gsl_rng_state(rng_), bytes.data(), bytes.size());
  }

private:
  gsl_rng *rng_;
};

} // namespace rc
