#include "core/ppo/model.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"

namespace tpgx::ppo {
namespace {

std::vector<int> network_sizes(int inputs, const std::vector<int>& hidden, int outputs) {
  std::vector<int> sizes{inputs};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(outputs);
  return sizes;
}

std::vector<double> sb3_gains(const std::vector<int>& hidden, double output_gain) {
  std::vector<double> gains(hidden.size(), std::sqrt(2.0));
  gains.push_back(output_gain);
  return gains;
}

// The shortest decimal that reads back as `x` in float; as a double it reads back to x too.
double short_decimal(float x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf - 1, x);
  *r.ptr = '\0';
  return std::strtod(buf, nullptr);
}

[[noreturn]] void fail(const std::string& origin, const std::string& field,
                       const std::string& reason) {
  throw ConfigError(origin + ": field '" + field + "': " + reason);
}

const nlohmann::json& member(const nlohmann::json& j, const char* key, const std::string& origin,
                             const std::string& field) {
  if (!j.is_object()) fail(origin, field, "expected a JSON object");
  const auto it = j.find(key);
  if (it == j.end()) fail(origin, field.empty() ? key : field + "." + key, "missing");
  return *it;
}

float read_float(const nlohmann::json& v, const std::string& origin, const std::string& field) {
  if (!v.is_number()) fail(origin, field, "expected a number, got " + v.dump());
  const double x = v.get<double>();
  if (!std::isfinite(x) || std::abs(x) > 3e38) fail(origin, field, "not a finite float32 value");
  return static_cast<float>(x);
}

}  // namespace

PpoModel::PpoModel(const PpoConfig& c, const forest::ForestConfig& e, std::uint64_t s)
    : config(c),
      env(e),
      seed(s),
      policy(network_sizes(e.n_lidar_beams, c.pi_layers, e.nb_actions), c.activation),
      value(network_sizes(e.n_lidar_beams, c.vf_layers, 1), c.activation) {
  Rng rng(hash_seq({s, 0x1417u}));
  orthogonal_init(policy, sb3_gains(c.pi_layers, 0.01), rng);
  orthogonal_init(value, sb3_gains(c.vf_layers, 1.0), rng);
}

double PpoModel::observation_scale() const {
  return config.observation == ObservationScale::Metres ? env.lidar_range : 1.0;
}

nlohmann::ordered_json mlp_to_json(const Mlp<float>& net) {
  nlohmann::ordered_json layers = nlohmann::ordered_json::array();
  const float* p = net.parameters();
  for (int l = 0; l < net.layers(); ++l) {
    const int in = net.sizes()[l], out = net.sizes()[l + 1];
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int r = 0; r < out; ++r) {
      nlohmann::ordered_json row = nlohmann::ordered_json::array();
      for (int c = 0; c < in; ++c)
        row.push_back(
            short_decimal(p[net.weight_offset(l) + static_cast<std::size_t>(c) * out + r]));
      rows.push_back(std::move(row));
    }
    nlohmann::ordered_json bias = nlohmann::ordered_json::array();
    for (int r = 0; r < out; ++r) bias.push_back(short_decimal(p[net.bias_offset(l) + r]));
    layers.push_back({{"weights", std::move(rows)}, {"bias", std::move(bias)}});
  }
  return {{"sizes", net.sizes()},
          {"activation", activation_name(net.activation())},
          {"layers", std::move(layers)}};
}

void mlp_from_json(const nlohmann::json& j, const std::string& origin, const std::string& field,
                   Mlp<float>& net) {
  const nlohmann::json& sizes = member(j, "sizes", origin, field);
  if (!sizes.is_array() || sizes != nlohmann::json(net.sizes()))
    fail(origin, field + ".sizes",
         "expected " + nlohmann::json(net.sizes()).dump() + " (from the config), got " +
             sizes.dump());
  const nlohmann::json& act = member(j, "activation", origin, field);
  if (act != activation_name(net.activation()))
    fail(origin, field + ".activation",
         "expected \"" + std::string(activation_name(net.activation())) + "\", got " + act.dump());
  const nlohmann::json& layers = member(j, "layers", origin, field);
  if (!layers.is_array() || static_cast<int>(layers.size()) != net.layers())
    fail(origin, field + ".layers",
         "expected an array of " + std::to_string(net.layers()) + " layers");
  float* p = net.parameters();
  for (int l = 0; l < net.layers(); ++l) {
    const int in = net.sizes()[l], out = net.sizes()[l + 1];
    const std::string lf = field + ".layers[" + std::to_string(l) + "]";
    const nlohmann::json& rows = member(layers[l], "weights", origin, lf);
    if (!rows.is_array() || static_cast<int>(rows.size()) != out)
      fail(origin, lf + ".weights", "expected " + std::to_string(out) + " rows");
    for (int r = 0; r < out; ++r) {
      const std::string rf = lf + ".weights[" + std::to_string(r) + "]";
      if (!rows[r].is_array() || static_cast<int>(rows[r].size()) != in)
        fail(origin, rf, "expected " + std::to_string(in) + " numbers");
      for (int c = 0; c < in; ++c)
        p[net.weight_offset(l) + static_cast<std::size_t>(c) * out + r] =
            read_float(rows[r][c], origin, rf);
    }
    const nlohmann::json& bias = member(layers[l], "bias", origin, lf);
    if (!bias.is_array() || static_cast<int>(bias.size()) != out)
      fail(origin, lf + ".bias", "expected " + std::to_string(out) + " numbers");
    for (int r = 0; r < out; ++r)
      p[net.bias_offset(l) + r] = read_float(bias[r], origin, lf + ".bias");
  }
}

nlohmann::ordered_json model_to_json(const PpoModel& m) {
  nlohmann::ordered_json j;
  j["format"] = kModelFormat;
  j["version"] = kModelVersion;
  j["config"] = nlohmann::ordered_json::parse(ppo_config_to_json(m.config).dump());
  j["provenance"] = {
      {"env", nlohmann::ordered_json::parse(forest::forest_config_to_json(m.env).dump())},
      {"seed", m.seed},
      {"steps_trained", m.steps_trained},
      {"updates", m.updates},
      {"precision", "float32"}};
  if (!m.commit.empty()) j["provenance"]["commit"] = m.commit;
  j["network"] = {{"policy", mlp_to_json(m.policy)}, {"value", mlp_to_json(m.value)}};
  return j;
}

PpoModel model_from_json(const nlohmann::json& j, const std::string& origin) {
  if (!j.is_object()) throw ConfigError(origin + ": top level: expected a JSON object");
  const nlohmann::json& format = member(j, "format", origin, "");
  if (format != kModelFormat)
    fail(origin, "format", std::string("expected \"") + kModelFormat + "\", got " + format.dump());
  const nlohmann::json& version = member(j, "version", origin, "");
  if (version != kModelVersion)
    fail(origin, "version",
         "version " + version.dump() + " is not supported (this build reads " +
             std::to_string(kModelVersion) + ")");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "format" && it.key() != "version" && it.key() != "config" &&
        it.key() != "provenance" && it.key() != "network")
      fail(origin, it.key(), "unknown key");
  const PpoConfig config =
      ppo_config_from_json(member(j, "config", origin, ""), origin + " (config)");
  const nlohmann::json& prov = member(j, "provenance", origin, "");
  const forest::ForestConfig env = forest::forest_config_from_json(
      member(prov, "env", origin, "provenance"), origin + " (provenance.env)");
  auto read_u64 = [&](const char* key) {
    const nlohmann::json& v = member(prov, key, origin, "provenance");
    if (!v.is_number_unsigned())
      fail(origin, std::string("provenance.") + key,
           "expected a non-negative integer, got " + v.dump());
    return v.get<std::uint64_t>();
  };
  PpoModel m(config, env, read_u64("seed"));
  m.steps_trained = read_u64("steps_trained");
  m.updates = static_cast<long>(read_u64("updates"));
  if (const auto it = prov.find("commit"); it != prov.end()) {
    if (!it->is_string()) fail(origin, "provenance.commit", "expected a string, got " + it->dump());
    m.commit = it->get<std::string>();
  }
  const nlohmann::json& net = member(j, "network", origin, "");
  mlp_from_json(member(net, "policy", origin, "network"), origin, "network.policy", m.policy);
  mlp_from_json(member(net, "value", origin, "network"), origin, "network.value", m.value);
  return m;
}

void save_model(const PpoModel& model, const std::filesystem::path& path) {
  write_file_atomic(path, model_to_json(model).dump(1) + "\n");
}

PpoModel load_model(const std::filesystem::path& path) {
  return model_from_json(load_json_file(path), path.string());
}

bool is_model_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const std::size_t key = head.find("\"format\"");
  if (key == std::string::npos) return false;
  std::size_t at = key + 8;
  while (at < head.size() && (head[at] == ' ' || head[at] == '\n' || head[at] == '\r' ||
                              head[at] == '\t' || head[at] == ':'))
    ++at;
  const std::string expected = std::string("\"") + kModelFormat + "\"";
  return head.compare(at, expected.size(), expected) == 0;
}

train::PolicyFactory greedy_policy(const PpoModel& model) {
  auto net = std::make_shared<const Mlp<float>>(model.policy);
  const double scale = model.observation_scale();
  return [net, scale]() -> train::Policy {
    auto local = std::make_shared<Mlp<float>>(*net);
    auto input = std::make_shared<AlignedVector<float>>(static_cast<std::size_t>(local->inputs()));
    return [local, input, scale](const double* obs) {
      network_input(obs, local->inputs(), scale, input->data());
      const float* z = local->forward(input->data(), 1);
      int best = 0;
      for (int a = 1; a < local->outputs(); ++a)
        if (z[a] > z[best]) best = a;
      return best;
    };
  };
}

}  // namespace tpgx::ppo
