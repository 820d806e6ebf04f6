// Keyword options, observation views and observation batches read from Python.
#include "python/src/py_common.hpp"

#include <string>

#include "sim/common/error.hpp"

namespace fastsim::py {
namespace {

template <class T>
T get(const pyb::handle& v, const std::string& key, const char* type) {
  try {
    return v.cast<T>();
  } catch (const pyb::cast_error&) {
    throw InputError("option " + key + " must be " + type + ", got " + std::string(pyb::str(v)));
  }
}

}  // namespace

EnvOptions options_from_kwargs(const pyb::dict& kw) {
  EnvOptions o;
  for (const auto& [k, v] : kw) {
    const std::string key = pyb::str(k);
    if (v.is_none()) continue;  // None: the default
    if (key == "map") o.map = get<std::string>(v, key, "a map name");
    else if (key == "num_envs") o.num_envs = get<int>(v, key, "an integer");
    else if (key == "av_share") o.av_share = get<double>(v, key, "a number");
    else if (key == "obs_range") o.obs_range_m = get<double>(v, key, "a number (m)");
    else if (key == "variant") o.variant = get<std::string>(v, key, "dvc, cvc or cvtsc");
    else if (key == "split") o.split = get<std::string>(v, key, "train or eval");
    else if (key == "seed") o.seed = get<uint64_t>(v, key, "an integer >= 0");
    else if (key == "cf") o.car_follow = get<std::string>(v, key, "krauss or idm");
    else if (key == "threads") o.threads = get<int>(v, key, "an integer");
    else if (key == "demand") o.demand_vph = get<double>(v, key, "a number (veh/h)");
    else if (key == "episode_duration") o.episode_duration_s = get<double>(v, key, "a number (s)");
    else if (key == "conservative_avs") o.conservative_avs = get<bool>(v, key, "True or False");
    else if (key == "reward_form") o.reward_form = get<std::string>(v, key, "per_vehicle or paper");
    else if (key == "maps_dir") o.maps_dir = get<std::string>(v, key, "a directory");
    else throw InputError("unknown option '" + key + "'");
  }
  return o;
}

pyb::dict observation_views(rl::BatchBuffers& b, const pyb::capsule& base) {
  const pyb::ssize_t B = b.B, C = b.C, N = b.N;
  pyb::dict d;
  d["state_mask"] = view_array({B, C}, b.state_mask.data(), base);
  d["features"] = view_array({B, C, rl::kFeatures}, b.features.data(), base);
  d["av_mask"] = view_array({B, N}, b.av_mask.data(), base);
  d["av_row"] = view_array({B, N}, b.av_row.data(), base);
  d["obs_mask"] = view_array({B, N, C}, b.obs_mask.data(), base);
  d["action_mask"] = view_array({B, N, rl::kActions}, b.action_mask.data(), base);
  return d;
}

namespace {

template <class T>
pyb::array_t<T> checked(const pyb::dict& obs, const char* key, int ndim_single, bool batched) {
  if (!obs.contains(key)) throw InputError(std::string("observation has no '") + key + "'");
  const pyb::array a = pyb::array::ensure(obs[key]);
  if (!a) throw InputError(std::string("observation '") + key + "' is not an array");
  const int want = ndim_single + (batched ? 1 : 0);
  if (a.ndim() != want)
    throw InputError(std::string("observation '") + key + "' must have " + std::to_string(want) + " axes, got " +
                     std::to_string(a.ndim()));
  return pyb::array_t<T, pyb::array::c_style | pyb::array::forcecast>::ensure(a);
}

}  // namespace

SampleBatch read_sample_batch(const pyb::dict& obs) {
  SampleBatch s;
  {
    if (!obs.contains("state_mask")) throw InputError("observation has no 'state_mask'");
    s.batched = pyb::array::ensure(obs["state_mask"]).ndim() == 2;
  }
  const bool b = s.batched;
  auto sm = checked<float>(obs, "state_mask", 1, b), f = checked<float>(obs, "features", 2, b),
       am = checked<float>(obs, "av_mask", 1, b), om = checked<float>(obs, "obs_mask", 2, b),
       acm = checked<float>(obs, "action_mask", 2, b);
  auto row = checked<int32_t>(obs, "av_row", 1, b);
  const int o = b ? 1 : 0;
  s.S = b ? static_cast<int>(sm.shape(0)) : 1;
  s.C = static_cast<int>(sm.shape(o));
  s.N = static_cast<int>(am.shape(o));
  auto expect = [&](const pyb::array& a, const char* key, std::vector<pyb::ssize_t> shape) {
    if (b) shape.insert(shape.begin(), s.S);
    for (size_t k = 0; k < shape.size(); ++k)
      if (a.shape(static_cast<pyb::ssize_t>(k)) != shape[k])
        throw InputError(std::string("observation '") + key + "' has axis " + std::to_string(k) + " of size " +
                         std::to_string(a.shape(static_cast<pyb::ssize_t>(k))) + ", expected " +
                         std::to_string(shape[k]));
  };
  expect(f, "features", {s.C, rl::kFeatures});
  expect(row, "av_row", {s.N});
  expect(om, "obs_mask", {s.N, s.C});
  expect(acm, "action_mask", {s.N, rl::kActions});
  s.state_mask = sm.data();
  s.features = f.data();
  s.av_mask = am.data();
  s.obs_mask = om.data();
  s.action_mask = acm.data();
  s.av_row = row.data();
  s.keep = {sm, f, am, om, acm, row};
  return s;
}

}  // namespace fastsim::py
