// Every random stream of the project in one table: which (seed, stream) pair of sim/common/rng.hpp each
// consumer draws from. Distinct constants keep the streams apart (a new consumer takes a new one here);
// changing one changes every result drawn from it.
#pragma once
#include <cstdint>

namespace fastsim::rng_streams {

// Simulator.
constexpr uint64_t kDawdling = 0xDA3D1E;             // a world's in-step randomness (Krauss dawdling), per reset seed
constexpr uint64_t kEpisodeDawdlingBase = 0xD1CE0000;  // + episode: the reset seed of a fastsim-run episode
// Episode sets (sim/traffic/episodes.cpp) draw from streams hashed from (split, condition, index).
constexpr uint64_t kConstantArrivalsBase = 0;          // + episode: fastsim-run --split constant
constexpr uint64_t kUniformArrivalsBase = 0xCA9AC17;   // + stream: validation's capacity mode (uniform arrivals)
constexpr uint64_t kSoakBase = 0x50A4;                 // + episode: fastsim-soak's random scenes
// RL.
constexpr uint64_t kEnvEpisodeXor = 0xD1CE;     // ^ episode stream: an env's reset seed (its world's dawdling)
constexpr uint64_t kEvalSamplingXor = 0xE7A1;   // ^ episode stream: sampled actions in evaluation
constexpr uint64_t kNetworkInit = 0x1417;       // the actor-critic's initial parameters
constexpr uint64_t kPolicySamplingBase = 0xAC7000;  // + environment: the trainer's action sampling

}  // namespace fastsim::rng_streams
