#include "core/ppo/trainer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <exception>
#include <functional>
#include <numeric>
#include <thread>
#include <variant>

#include "core/env/episode.hpp"
#include "core/ppo/gae.hpp"
#include "core/ppo/loss.hpp"
#include "core/ppo/minibatch.hpp"
#include "core/ppo/optimizer.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/build_info.hpp"
#include "core/util/cbor_file.hpp"
#include "core/util/json_config.hpp"
#include "core/util/json_reader.hpp"
#include "core/util/thread_pool.hpp"

namespace tpgx::ppo {
namespace {

constexpr const char* kCheckpointFormat = "tpg-explain-ppo-checkpoint";
constexpr int kCheckpointVersion = 1;
constexpr std::size_t kRecentEpisodes = 100;
// Purposes of the hashed random streams.
constexpr std::uint64_t kActionStream = 0xAC7, kPermutationStream = 0x9E4;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A hint to the core that this is a spin-wait (frees the pipeline for the other hyper-thread).
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Two threads meeting once per minibatch: spin briefly (the partner is usually microseconds
// away), then sleep on the atomic so a shared machine is not burnt.
class PairBarrier {
 public:
  void arrive_and_wait() {
    const unsigned phase = phase_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == 1) {
      arrived_.store(0, std::memory_order_relaxed);
      phase_.store(phase + 1, std::memory_order_release);
      phase_.notify_one();
      return;
    }
    for (int i = 0; i < 2000; ++i) {
      if (phase_.load(std::memory_order_acquire) != phase) return;
      cpu_relax();
    }
    while (phase_.load(std::memory_order_acquire) == phase)
      phase_.wait(phase, std::memory_order_acquire);
  }

 private:
  std::atomic<unsigned> arrived_{0}, phase_{0};
};

struct EpisodeRecord {
  double ret = 0;
  int length = 0;
  Outcome outcome = Outcome::Running;
};

struct EnvState {
  std::uint64_t episodes = 0;  // finished so far; numbers the current episode's seed
  std::vector<int> actions;    // of the current episode, to rebuild it on resume
  double ret = 0;
  int length = 0;
};

// A group's episodes, of the one concrete type of the run's environment: the rollout loop is a
// template over it (as train::evaluate through env::with_episode), so stepping the forest is a
// direct call, never a virtual one.
using Episodes = std::variant<std::vector<env::ForestEpisode>, std::vector<env::CorridorEpisode>>;

Episodes make_episodes(const env::EnvConfig& config, int count) {
  const auto n = static_cast<std::size_t>(count);
  if (const forest::ForestConfig* forest = config.forest())
    return std::vector<env::ForestEpisode>(n, env::ForestEpisode(*forest));
  return std::vector<env::CorridorEpisode>(n, env::CorridorEpisode(*config.corridor()));
}

// A fixed share of the environments, stepped together with one batched forward pass.
struct Group {
  int first = 0, count = 0;
  Episodes envs;
  Mlp<float> policy, value;  // copies of the current networks (each forward has its workspace)
  AlignedVector<float> input, terminal_input, log_prob;
  std::vector<double> step_values;
  std::vector<EpisodeRecord> finished;
};

struct PolicyStats {
  double loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
};

}  // namespace

std::uint64_t training_episode_seed(std::uint64_t run_seed, int env_index, std::uint64_t episode) {
  return hash_seq({run_seed, static_cast<std::uint64_t>(env_index), episode}) | (1ULL << 63);
}

struct PpoTrainer::Impl {
  TrainerSetup setup;
  PpoConfig c;
  int threads = 1;
  int obs_size, nb_actions;
  double obs_scale;
  PpoModel model;
  Adam<float> adam_policy, adam_value;
  std::vector<EnvState> env_states;
  std::vector<Group> groups;
  std::deque<EpisodeRecord> recent;
  long episodes_total = 0;

  // The rollout, env-major (environment e, step t at e * n_steps + t).
  AlignedVector<float> obs, old_log_prob;
  std::vector<int> actions;
  std::vector<double> values, rewards, advantages, returns, last_values;
  std::vector<std::uint8_t> done;
  std::vector<std::vector<int>> permutations;

  // Minibatch work areas of each side.
  struct PolicySide {
    AlignedVector<float> x, old_log_prob, advantages, grad_logits, grad;
    std::vector<int> actions;
    PolicyStats stats;
  } pi;
  struct ValueSide {
    AlignedVector<float> x, returns, grad_values, grad;
    double loss = 0;
  } vf;
  PairBarrier barrier;
  double squared_norms[2][2] = {};   // [minibatch parity][policy, value]
  std::unique_ptr<ThreadPool> pair;  // with 2 threads: the two halves of each step at once

  explicit Impl(const TrainerSetup& s)
      : setup(s),
        c(s.config),
        obs_size(s.env.observation_size()),
        nb_actions(s.env.nb_actions()),
        model(s.config, s.env, s.seed),
        adam_policy(model.policy.parameter_count(), adam_settings(s.config)),
        adam_value(model.value.parameter_count(), adam_settings(s.config)) {
    model.commit = source_commit();
    obs_scale = model.observation_scale();
    const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads = std::clamp(s.threads > 0 ? s.threads : hw, 1, 2);
    env_states.resize(static_cast<std::size_t>(c.n_envs));
    const int nb_groups = std::min(2, c.n_envs);
    for (int g = 0; g < nb_groups; ++g) {
      const int first = g * c.n_envs / nb_groups, last = (g + 1) * c.n_envs / nb_groups;
      Group group{first,
                  last - first,
                  make_episodes(s.env, last - first),
                  model.policy,
                  model.value,
                  {},
                  {},
                  {},
                  {},
                  {}};
      std::visit(
          [&](auto& envs) {
            for (int j = 0; j < group.count; ++j)
              envs[static_cast<std::size_t>(j)].reset(training_episode_seed(s.seed, first + j, 0));
          },
          group.envs);
      group.input.resize(static_cast<std::size_t>(obs_size) * group.count);
      group.terminal_input.resize(static_cast<std::size_t>(obs_size));
      group.log_prob.resize(static_cast<std::size_t>(nb_actions));
      group.step_values.resize(static_cast<std::size_t>(group.count));
      groups.push_back(std::move(group));
    }
    const std::size_t n = static_cast<std::size_t>(c.rollout_size());
    obs.resize(n * obs_size);
    old_log_prob.resize(n);
    actions.resize(n);
    values.resize(n);
    rewards.resize(n);
    advantages.resize(n);
    returns.resize(n);
    done.resize(n);
    last_values.resize(static_cast<std::size_t>(c.n_envs));
    const std::size_t b = static_cast<std::size_t>(c.batch_size);
    pi.x.resize(b * obs_size);
    pi.old_log_prob.resize(b);
    pi.advantages.resize(b);
    pi.actions.resize(b);
    pi.grad_logits.resize(b * nb_actions);
    pi.grad.resize(model.policy.parameter_count());
    vf.x.resize(b * obs_size);
    vf.returns.resize(b);
    vf.grad_values.resize(b);
    vf.grad.resize(model.value.parameter_count());
    if (threads == 2) pair = std::make_unique<ThreadPool>(2);
  }

  static AdamSettings adam_settings(const PpoConfig& c) {
    return {c.learning_rate, c.adam_beta1, c.adam_beta2, c.adam_eps};
  }

  void both(const std::function<void()>& a, const std::function<void()>& b) {
    if (pair) {
      pair->run(2, [&](int t) { t == 0 ? a() : b(); });
    } else {
      a();
      b();
    }
  }

  int sample(const float* log_prob, Rng& rng) const {
    const double u = rng.uniform01();
    double acc = 0;
    for (int a = 0; a < nb_actions; ++a) {
      acc += std::exp(static_cast<double>(log_prob[a]));
      if (u < acc) return a;
    }
    return nb_actions - 1;  // u beyond the rounded total
  }

  void collect(Group& g) {
    std::visit([&](auto& envs) { collect(g, envs); }, g.envs);
  }

  // One rollout of the group's episodes (`envs` is g.envs, of its concrete type).
  template <class Episode>
  void collect(Group& g, std::vector<Episode>& envs) {
    std::copy_n(model.policy.parameters(), model.policy.parameter_count(), g.policy.parameters());
    std::copy_n(model.value.parameters(), model.value.parameter_count(), g.value.parameters());
    g.finished.clear();
    std::vector<Rng> rngs;
    for (int j = 0; j < g.count; ++j)
      rngs.emplace_back(
          hash_seq({setup.seed, kActionStream, static_cast<std::uint64_t>(g.first + j),
                    static_cast<std::uint64_t>(model.updates)}));
    const std::size_t in = static_cast<std::size_t>(obs_size);
    for (int t = 0; t < c.n_steps; ++t) {
      for (int j = 0; j < g.count; ++j)
        network_input(envs[j].observation(), obs_size, obs_scale, g.input.data() + j * in);
      const float* logits = g.policy.forward(g.input.data(), g.count);
      const float* v = g.value.forward(g.input.data(), g.count);
      std::copy_n(v, g.count, g.step_values.data());  // the value net runs again at truncations
      for (int j = 0; j < g.count; ++j) {
        const int e = g.first + j;
        const std::size_t i = static_cast<std::size_t>(e) * c.n_steps + t;
        log_softmax(logits + static_cast<std::size_t>(j) * nb_actions, nb_actions,
                    g.log_prob.data());
        const int a = sample(g.log_prob.data(), rngs[j]);
        std::copy_n(g.input.data() + j * in, in, obs.data() + i * in);
        actions[i] = a;
        old_log_prob[i] = g.log_prob[a];
        values[i] = g.step_values[j];
        Episode& env = envs[j];
        EnvState& st = env_states[e];
        const Outcome outcome = env.step(a);
        double r = env.last_ppo_reward();
        st.ret += r;
        ++st.length;
        if (outcome == Outcome::Truncated) {  // time limit: bootstrap from V(terminal obs)
          network_input(env.observation(), obs_size, obs_scale, g.terminal_input.data());
          r += c.gamma * g.value.forward(g.terminal_input.data(), 1)[0];
        }
        rewards[i] = r;
        done[i] = outcome != Outcome::Running;
        if (done[i]) {
          g.finished.push_back({st.ret, st.length, outcome});
          ++st.episodes;
          st.ret = 0;
          st.length = 0;
          st.actions.clear();
          env.reset(training_episode_seed(setup.seed, e, st.episodes));
        } else {
          st.actions.push_back(a);
        }
      }
    }
    for (int j = 0; j < g.count; ++j)
      network_input(envs[j].observation(), obs_size, obs_scale, g.input.data() + j * in);
    const float* v = g.value.forward(g.input.data(), g.count);
    for (int j = 0; j < g.count; ++j) last_values[static_cast<std::size_t>(g.first + j)] = v[j];
  }

  void make_permutations() {
    Rng rng(hash_seq({setup.seed, kPermutationStream, static_cast<std::uint64_t>(model.updates)}));
    permutations.resize(static_cast<std::size_t>(c.n_epochs));
    for (auto& p : permutations) {
      p.resize(static_cast<std::size_t>(c.rollout_size()));
      std::iota(p.begin(), p.end(), 0);
      for (std::size_t i = p.size() - 1; i > 0; --i) std::swap(p[i], p[rng.below(i + 1)]);
    }
  }

  // Gradient of the policy terms over samples idx[0, n); returns its squared norm.
  double policy_gradient(const int* idx, int n) {
    const std::size_t in = static_cast<std::size_t>(obs_size);
    for (int k = 0; k < n; ++k) {
      const std::size_t i = static_cast<std::size_t>(idx[k]);
      std::copy_n(obs.data() + i * in, in, pi.x.data() + k * in);
      pi.actions[k] = actions[i];
      pi.old_log_prob[k] = old_log_prob[i];
      pi.advantages[k] = static_cast<float>(advantages[i]);
    }
    const SideGradient g = ppo::policy_gradient<float>(
        model.policy,
        {pi.x.data(), pi.actions.data(), pi.old_log_prob.data(), pi.advantages.data(), n}, c,
        pi.grad_logits.data(), pi.grad.data());
    pi.stats.loss += g.policy.loss;
    pi.stats.entropy += g.policy.entropy;
    pi.stats.approx_kl += g.policy.approx_kl;
    pi.stats.clip_fraction += g.policy.clip_fraction;
    return g.squared_norm;
  }

  double value_gradient(const int* idx, int n) {
    const std::size_t in = static_cast<std::size_t>(obs_size);
    for (int k = 0; k < n; ++k) {
      const std::size_t i = static_cast<std::size_t>(idx[k]);
      std::copy_n(obs.data() + i * in, in, vf.x.data() + k * in);
      vf.returns[k] = static_cast<float>(returns[i]);
    }
    const SideGradient g = ppo::value_gradient<float>(
        model.value, {vf.x.data(), vf.returns.data(), n}, c, vf.grad_values.data(), vf.grad.data());
    vf.loss += g.value_loss;
    return g.squared_norm;
  }

  void apply(Mlp<float>& net, Adam<float>& adam, AlignedVector<float>& grad, double squared_total) {
    apply_gradient(net, adam, grad.data(), squared_total, c.max_grad_norm);
  }

  // n_epochs passes over fresh permutations, one Adam step per minibatch (the last one of an
  // epoch may be short). The two sides meet once per minibatch to share the gradient norm.
  long train() {
    make_permutations();
    pi.stats = {};
    vf.loss = 0;
    const int n = c.rollout_size(), b = c.batch_size;
    auto side = [&](bool policy) {
      long step = 0;
      for (const auto& perm : permutations)
        for (int start = 0; start < n; start += b, ++step) {
          const int count = std::min(b, n - start);
          double* norms = squared_norms[step & 1];
          norms[policy ? 0 : 1] = policy ? policy_gradient(perm.data() + start, count)
                                         : value_gradient(perm.data() + start, count);
          barrier.arrive_and_wait();
          const double total = norms[0] + norms[1];
          if (policy)
            apply(model.policy, adam_policy, pi.grad, total);
          else
            apply(model.value, adam_value, vf.grad, total);
        }
      return step;
    };
    long steps = 0;
    if (pair) {
      pair->run(2, [&](int t) {
        if (t == 0)
          steps = side(true);
        else
          side(false);
      });
    } else {
      for (const auto& perm : permutations)
        for (int start = 0; start < n; start += b, ++steps) {
          const int count = std::min(b, n - start);
          const double pi_norm = policy_gradient(perm.data() + start, count);
          const double total = pi_norm + value_gradient(perm.data() + start, count);
          apply(model.policy, adam_policy, pi.grad, total);
          apply(model.value, adam_value, vf.grad, total);
        }
    }
    return steps;
  }

  double explained_variance() const {
    double mr = 0, md = 0;
    const std::size_t n = returns.size();
    for (std::size_t i = 0; i < n; ++i) {
      mr += returns[i];
      md += returns[i] - values[i];
    }
    mr /= n;
    md /= n;
    double vr = 0, vd = 0;
    for (std::size_t i = 0; i < n; ++i) {
      vr += (returns[i] - mr) * (returns[i] - mr);
      const double d = returns[i] - values[i] - md;
      vd += d * d;
    }
    return vr == 0 ? 0 : 1 - vd / vr;
  }

  void remember(const EpisodeRecord& e) {
    recent.push_back(e);
    if (recent.size() > kRecentEpisodes) recent.pop_front();
    ++episodes_total;
  }

  UpdateReport run_update() {
    UpdateReport r;
    const auto t0 = Clock::now();
    if (groups.size() == 2)
      both([&] { collect(groups[0]); }, [&] { collect(groups[1]); });
    else
      collect(groups[0]);
    for (const Group& g : groups)
      for (const EpisodeRecord& e : g.finished) remember(e);
    compute_gae(
        {c.n_envs, c.n_steps, rewards.data(), values.data(), done.data(), last_values.data()},
        c.gamma, c.gae_lambda, advantages.data(), returns.data());
    r.rollout_seconds = seconds_since(t0);
    const auto t1 = Clock::now();
    const long minibatches = train();
    r.train_seconds = seconds_since(t1);
    model.updates += 1;
    model.steps_trained += static_cast<std::uint64_t>(c.rollout_size());
    r.update = model.updates;
    r.steps = model.steps_trained;
    r.episodes = episodes_total;
    r.recent_episodes = static_cast<int>(recent.size());
    for (const EpisodeRecord& e : recent) {
      r.mean_return += e.ret;
      r.mean_length += e.length;
      r.goal_rate += e.outcome == Outcome::Goal;
      r.collision_rate += e.outcome == Outcome::Collision;
    }
    if (!recent.empty()) {
      const double k = static_cast<double>(recent.size());
      r.mean_return /= k;
      r.mean_length /= k;
      r.goal_rate /= k;
      r.collision_rate /= k;
    }
    const double m = static_cast<double>(minibatches);
    r.policy_loss = pi.stats.loss / m;
    r.entropy = pi.stats.entropy / m;
    r.approx_kl = pi.stats.approx_kl / m;
    r.clip_fraction = pi.stats.clip_fraction / m;
    r.value_loss = vf.loss / m;
    r.explained_variance = explained_variance();
    return r;
  }
};

PpoTrainer::PpoTrainer(const TrainerSetup& setup) : impl_(std::make_unique<Impl>(setup)) {}
PpoTrainer::~PpoTrainer() = default;
UpdateReport PpoTrainer::run_update() { return impl_->run_update(); }
std::uint64_t PpoTrainer::steps() const { return impl_->model.steps_trained; }
long PpoTrainer::updates() const { return impl_->model.updates; }
int PpoTrainer::threads() const { return impl_->threads; }
const PpoModel& PpoTrainer::model() const { return impl_->model; }

namespace {

nlohmann::json floats(const std::vector<float>& v) { return nlohmann::json(v); }
nlohmann::json floats(const float* p, std::size_t n) {
  return nlohmann::json(std::vector<float>(p, p + n));
}

void read_floats(const JsonReader& in, float* out, std::size_t n) {
  in.array_size(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<float>(in.at(i).real());
}

// A counter of the run (updates, steps, episodes): a non-negative integer below 2^62.
long read_count(const JsonReader& in) { return static_cast<long>(in.integer(0, 1LL << 62)); }

}  // namespace

void PpoTrainer::save_checkpoint(const std::filesystem::path& path) const {
  const Impl& m = *impl_;
  nlohmann::json envs = nlohmann::json::array();
  for (const EnvState& s : m.env_states)
    envs.push_back({{"episodes", s.episodes}, {"actions", s.actions}});
  nlohmann::json recent = nlohmann::json::array();
  for (const EpisodeRecord& e : m.recent)
    recent.push_back({e.ret, e.length, static_cast<int>(e.outcome)});
  const nlohmann::json j = {
      {"format", kCheckpointFormat},
      {"version", kCheckpointVersion},
      {"config", ppo_config_to_json(m.c)},
      {"env", env::env_config_to_json(m.setup.env)},
      {"seed", m.setup.seed},
      {"updates", m.model.updates},
      {"steps", m.model.steps_trained},
      {"episodes", m.episodes_total},
      {"policy", floats(m.model.policy.parameters(), m.model.policy.parameter_count())},
      {"value", floats(m.model.value.parameters(), m.model.value.parameter_count())},
      {"adam_steps", m.adam_policy.steps},
      {"policy_m", floats(m.adam_policy.m)},
      {"policy_v", floats(m.adam_policy.v)},
      {"value_m", floats(m.adam_value.m)},
      {"value_v", floats(m.adam_value.v)},
      {"envs", envs},
      {"recent", recent}};
  write_cbor_atomic(path, j);
}

void PpoTrainer::load_checkpoint(const std::filesystem::path& path) {
  Impl& m = *impl_;
  const std::string origin = path.string();
  const nlohmann::json j = read_cbor_file(path, "PPO checkpoint");
  const JsonReader in(j, origin);
  in.expect_object();
  if (in["format"].json() != kCheckpointFormat)
    in["format"].fail("not a PPO checkpoint" + in["format"].got());
  if (in["version"].json() != kCheckpointVersion)
    in["version"].fail("not a version " + std::to_string(kCheckpointVersion) + " PPO checkpoint" +
                       in["version"].got());
  if (ppo_config_from_json(in["config"].json(), origin) != m.c)
    in["config"].fail("the checkpoint was written with another PPO config");
  if (env::env_config_from_json(in["env"].json(), origin) != m.setup.env)
    in["env"].fail("the checkpoint was written with another environment");
  if (in["seed"].uint64() != m.setup.seed)
    in["seed"].fail("the checkpoint was written with seed " + in["seed"].json().dump() + ", not " +
                    std::to_string(m.setup.seed));
  read_floats(in["policy"], m.model.policy.parameters(), m.model.policy.parameter_count());
  read_floats(in["value"], m.model.value.parameters(), m.model.value.parameter_count());
  read_floats(in["policy_m"], m.adam_policy.m.data(), m.adam_policy.m.size());
  read_floats(in["policy_v"], m.adam_policy.v.data(), m.adam_policy.v.size());
  read_floats(in["value_m"], m.adam_value.m.data(), m.adam_value.m.size());
  read_floats(in["value_v"], m.adam_value.v.data(), m.adam_value.v.size());
  m.adam_policy.steps = m.adam_value.steps = read_count(in["adam_steps"]);
  m.model.updates = read_count(in["updates"]);
  m.model.steps_trained = static_cast<std::uint64_t>(read_count(in["steps"]));
  m.episodes_total = read_count(in["episodes"]);
  const JsonReader envs = in["envs"];
  if (!envs.json().is_array() || envs.json().size() != m.env_states.size())
    envs.fail("expected " + std::to_string(m.env_states.size()) + " environments");
  for (Group& g : m.groups)
    for (int k = 0; k < g.count; ++k) {
      const int e = g.first + k;
      EnvState& s = m.env_states[static_cast<std::size_t>(e)];
      const JsonReader state = envs.at(static_cast<std::size_t>(e));
      s.episodes = state["episodes"].uint64();
      // Checked before narrowing: 2^32 + 1 must not read as action 1.
      const JsonReader actions = state["actions"];
      s.actions.clear();
      for (std::size_t a = 0, n = actions.array_size(); a < n; ++a)
        s.actions.push_back(static_cast<int>(actions.at(a).integer(0, m.nb_actions - 1)));
      s.ret = 0;
      s.length = 0;
      // An episode is a pure function of (config, seed, actions): replay it.
      std::visit(
          [&](auto& envs) {
            auto& env = envs[static_cast<std::size_t>(k)];
            env.reset(training_episode_seed(m.setup.seed, e, s.episodes));
            for (int a : s.actions) {
              if (env.done()) actions.fail("does not replay");
              env.step(a);
              s.ret += env.last_ppo_reward();
              ++s.length;
            }
            if (env.done()) actions.fail("does not replay");
          },
          g.envs);
    }
  m.recent.clear();
  const JsonReader recent = in["recent"];
  if (!recent.json().is_array() || recent.json().size() > kRecentEpisodes)
    recent.fail("expected an array of at most " + std::to_string(kRecentEpisodes) + " episodes");
  for (std::size_t i = 0; i < recent.json().size(); ++i) {
    // [return, length, outcome]: a finished episode ended in a collision, the goal or truncation.
    const JsonReader episode = recent.at(i);
    if (episode.array_size() != 3) episode.fail("expected [return, length, outcome 1..3]");
    const double ret = episode.at(0).real();
    if (!std::isfinite(ret)) episode.at(0).fail("the return must be finite" + episode.at(0).got());
    const auto length = static_cast<int>(episode.at(1).integer(0, 1 << 30));
    const auto outcome = static_cast<Outcome>(episode.at(2).integer(
        static_cast<int>(Outcome::Collision), static_cast<int>(Outcome::Truncated)));
    m.recent.push_back({ret, length, outcome});
  }
}

}  // namespace tpgx::ppo
