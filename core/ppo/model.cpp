#include "core/ppo/model.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "core/util/atomic_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"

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

float read_float(const JsonReader& v) {
  const double x = v.real();
  if (!std::isfinite(x) || std::abs(x) > 3e38) v.fail("not a finite float32 value");
  return static_cast<float>(x);
}

}  // namespace

PpoModel::PpoModel(const PpoConfig& c, const env::EnvConfig& e, std::uint64_t s)
    : config(c),
      env(e),
      seed(s),
      policy(network_sizes(e.observation_size(), c.pi_layers, e.nb_actions()), c.activation),
      value(network_sizes(e.observation_size(), c.vf_layers, 1), c.activation) {
  Rng rng(hash_seq({s, 0x1417u}));
  orthogonal_init(policy, sb3_gains(c.pi_layers, 0.01), rng);
  orthogonal_init(value, sb3_gains(c.vf_layers, 1.0), rng);
}

double PpoModel::observation_scale() const {
  return config.observation == ObservationScale::Metres ? env.reading_range() : 1.0;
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

void mlp_from_json(const JsonReader& in, Mlp<float>& net) {
  const nlohmann::json expected_sizes(net.sizes());
  const JsonReader sizes = in["sizes"];
  if (sizes.json() != expected_sizes)
    sizes.fail("expected " + expected_sizes.dump() + " (from the config), got " +
               sizes.json().dump());
  const JsonReader act = in["activation"];
  if (act.json() != activation_name(net.activation()))
    act.fail("expected \"" + std::string(activation_name(net.activation())) + "\"" + act.got());
  const JsonReader layers = in["layers"];
  if (!layers.json().is_array() || static_cast<int>(layers.json().size()) != net.layers())
    layers.fail("expected an array of " + std::to_string(net.layers()) + " layers");
  float* p = net.parameters();
  for (int l = 0; l < net.layers(); ++l) {
    const int inputs = net.sizes()[l], out = net.sizes()[l + 1];
    const JsonReader layer = layers.at(static_cast<std::size_t>(l));
    const JsonReader rows = layer["weights"];
    if (!rows.json().is_array() || static_cast<int>(rows.json().size()) != out)
      rows.fail("expected " + std::to_string(out) + " rows");
    for (int r = 0; r < out; ++r) {
      const JsonReader row = rows.at(static_cast<std::size_t>(r));
      if (!row.json().is_array() || static_cast<int>(row.json().size()) != inputs)
        row.fail("expected " + std::to_string(inputs) + " numbers");
      for (int c = 0; c < inputs; ++c)
        p[net.weight_offset(l) + static_cast<std::size_t>(c) * out + r] =
            read_float(row.at(static_cast<std::size_t>(c)));
    }
    const JsonReader bias = layer["bias"];
    if (!bias.json().is_array() || static_cast<int>(bias.json().size()) != out)
      bias.fail("expected " + std::to_string(out) + " numbers");
    for (int r = 0; r < out; ++r)
      p[net.bias_offset(l) + r] = read_float(bias.at(static_cast<std::size_t>(r)));
  }
}

nlohmann::ordered_json model_to_json(const PpoModel& m) {
  nlohmann::ordered_json j;
  j["format"] = kModelFormat;
  j["version"] = kModelVersion;
  j["config"] = nlohmann::ordered_json::parse(ppo_config_to_json(m.config).dump());
  j["provenance"] = {
      // A forest's config as before the seam (no "kind"), a corridor's with its "kind".
      {"env", nlohmann::ordered_json::parse(env::env_config_to_json(m.env).dump())},
      {"seed", m.seed},
      {"steps_trained", m.steps_trained},
      {"updates", m.updates},
      {"precision", "float32"}};
  if (!m.commit.empty()) j["provenance"]["commit"] = m.commit;
  j["network"] = {{"policy", mlp_to_json(m.policy)}, {"value", mlp_to_json(m.value)}};
  return j;
}

PpoModel model_from_json(const nlohmann::json& j, const std::string& origin) {
  const JsonReader in(j, origin);
  in.expect_object();
  const JsonReader format = in["format"];
  if (format.json() != kModelFormat)
    format.fail(std::string("expected \"") + kModelFormat + "\"" + format.got());
  const JsonReader version = in["version"];
  if (version.json() != kModelVersion)
    version.fail("version " + version.json().dump() + " is not supported (this build reads " +
                 std::to_string(kModelVersion) + ")");
  static const char* const known[] = {"format",     "version", "config",
                                      "provenance", "network", nullptr};
  in.allow_only(known);
  const PpoConfig config = ppo_config_from_json(in["config"].json(), origin + " (config)");
  const JsonReader prov = in["provenance"];
  const env::EnvConfig env =
      env::env_config_from_json(prov["env"].json(), origin + " (provenance.env)");
  PpoModel m(config, env, prov["seed"].uint64());
  m.steps_trained = prov["steps_trained"].uint64();
  m.updates = static_cast<long>(prov["updates"].integer(0, INT64_MAX));
  if (prov.has("commit")) m.commit = prov["commit"].string();
  const JsonReader net = in["network"];
  mlp_from_json(net["policy"], m.policy);
  mlp_from_json(net["value"], m.value);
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
