// pegbt_btcpp_runner: load pegbt's exported BehaviorTree.CPP 4 XML in the real BehaviorTree.CPP
// and tick it on a simulated clock, one Tree::tickOnce() per control period, writing what came of
// each tree as one JSON line on stdout (docs/guide/btcpp.md, "The reference runner").
//
//   pegbt_btcpp_runner [--period-ms 8] [--time-limit-ms 60000] [--load-only] TREE.xml...
//
// Each TREE.xml has TREE.models beside it: the leaves of its <TreeNodesModel>, one line each
// (`node Action|Condition ID`, then `port in|out|inout NAME TYPE`), written by
// tools/btcpp/reference.py from that XML, so every leaf ID is registered with exactly the ports
// the export declares. The leaves replay pegbt's built-in leaves on the simulated clock (Wait,
// Succeed, Fail, CheckBlackboard); any other leaf succeeds at once, as pegbt's
// StandIn.succeed() does on the clock cell. Script, ScriptCondition and SetBlackboard are
// BT.CPP's own nodes.
//
// BT.CPP's Timeout and Delay arm wall-clock timers (TimerQueue) whose callbacks run on another
// thread: on an 8 ms grid that races the tick. They are replaced here, under the same IDs and
// ports (by BT.CPP's substitution rules), by the same code with its timers on the simulated clock: a timer fires between ticks,
// before the first tick at or after the instant it is due, and wakes the tree up as BT.CPP's does
// (so that tickOnce() ticks again in the same period, as it would after a real timer fired).

#include <behaviortree_cpp/bt_factory.h>
#include <behaviortree_cpp/decorator_node.h>
#include <behaviortree_cpp/action_node.h>
#include <behaviortree_cpp/condition_node.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace
{
// ---------------------------------------------------------------------------------------------
// the simulated clock and its timers

int64_t g_now_ms = 0;  // the time of the tick being run: tick index times the period

struct SimTimer
{
  int64_t due_ms;
  std::function<void(bool)> callback;  // argument: aborted, as TimerQueue's
  bool done = false;
};

// The timers of one node: the part of BT.CPP's TimerQueue its Timeout and Delay use.
class SimTimerQueue
{
public:
  uint64_t add(int64_t msec, std::function<void(bool)> callback)
  {
    timers_.push_back({ g_now_ms + msec, std::move(callback) });
    return timers_.size() - 1;
  }
  void cancel(uint64_t id)
  {
    if(id < timers_.size() && !timers_[id].done)
    {
      timers_[id].done = true;
      timers_[id].callback(true);
    }
  }
  void cancelAll()
  {
    for(uint64_t id = 0; id < timers_.size(); ++id)
    {
      cancel(id);
    }
    timers_.clear();
  }
  void fireDue()
  {
    for(auto& timer : timers_)
    {
      if(!timer.done && timer.due_ms <= g_now_ms)
      {
        timer.done = true;
        timer.callback(false);
      }
    }
  }

private:
  std::vector<SimTimer> timers_;
};

std::vector<SimTimerQueue*> g_queues;  // every queue of the tree being run, fired before each tick

// BT.CPP 4.10's TimeoutNode (src/decorators/timeout_node.cpp), its TimerQueue on the simulated clock
class SimTimeout : public BT::DecoratorNode
{
public:
  SimTimeout(const std::string& name, const BT::NodeConfig& config) : BT::DecoratorNode(name, config)
  {
    g_queues.push_back(&timer_);
  }
  static BT::PortsList providedPorts()
  {
    return { BT::InputPort<unsigned>("msec", "After a certain amount of time, "
                                             "halt() the child if it is still running.") };
  }

private:
  BT::NodeStatus tick() override
  {
    if(!getInput("msec", msec_))
    {
      throw BT::RuntimeError("Missing parameter [msec] in TimeoutNode");
    }
    if(!timeout_started_)
    {
      timeout_started_ = true;
      setStatus(BT::NodeStatus::RUNNING);
      child_halted_ = false;
      if(msec_ > 0)
      {
        timer_id_ = timer_.add(msec_, [this](bool aborted) {
          if(aborted)
          {
            return;
          }
          if(child()->status() == BT::NodeStatus::RUNNING)
          {
            child_halted_ = true;
            haltChild();
            emitWakeUpSignal();
          }
        });
      }
    }
    if(child_halted_)
    {
      timeout_started_ = false;
      return BT::NodeStatus::FAILURE;
    }
    const BT::NodeStatus child_status = child()->executeTick();
    if(BT::isStatusCompleted(child_status))
    {
      timeout_started_ = false;
      timer_.cancel(timer_id_);
      resetChild();
    }
    return child_status;
  }
  void halt() override
  {
    timeout_started_ = false;
    timer_.cancelAll();
    DecoratorNode::halt();
  }

  SimTimerQueue timer_;
  bool child_halted_ = false;
  uint64_t timer_id_ = 0;
  unsigned msec_ = 0;
  bool timeout_started_ = false;
};

// BT.CPP 4.10's DelayNode (src/decorators/delay_node.cpp), its TimerQueue on the simulated clock
class SimDelay : public BT::DecoratorNode
{
public:
  SimDelay(const std::string& name, const BT::NodeConfig& config) : BT::DecoratorNode(name, config)
  {
    g_queues.push_back(&timer_);
  }
  static BT::PortsList providedPorts()
  {
    return { BT::InputPort<unsigned>("delay_msec", "Tick the child after a few milliseconds") };
  }

private:
  BT::NodeStatus tick() override
  {
    if(!getInput("delay_msec", msec_))
    {
      throw BT::RuntimeError("Missing parameter [delay_msec] in DelayNode");
    }
    if(!delay_started_)
    {
      delay_complete_ = false;
      delay_aborted_ = false;
      delay_started_ = true;
      setStatus(BT::NodeStatus::RUNNING);
      timer_id_ = timer_.add(msec_, [this](bool aborted) {
        delay_complete_ = !aborted;
        if(!aborted)
        {
          emitWakeUpSignal();
        }
      });
    }
    // a timer of 0 ms: a real one fires at once, and its wake-up ticks the tree again within this
    // tickOnce(), which ticks the child in this period; firing it here comes to the same
    timer_.fireDue();
    if(delay_aborted_)
    {
      delay_aborted_ = false;
      delay_started_ = false;
      return BT::NodeStatus::FAILURE;
    }
    if(delay_complete_)
    {
      const BT::NodeStatus child_status = child()->executeTick();
      if(BT::isStatusCompleted(child_status))
      {
        delay_started_ = false;
        delay_aborted_ = false;
        resetChild();
      }
      return child_status;
    }
    return BT::NodeStatus::RUNNING;
  }
  void halt() override
  {
    delay_started_ = false;
    timer_.cancelAll();
    DecoratorNode::halt();
  }

  SimTimerQueue timer_;
  uint64_t timer_id_ = 0;
  unsigned msec_ = 0;
  bool delay_started_ = false;
  bool delay_complete_ = false;
  bool delay_aborted_ = false;
};

// ---------------------------------------------------------------------------------------------
// the leaves: pegbt's built-in leaves on the simulated clock (skills/leaves/builtin.py)

double seconds(int64_t ms)
{
  return static_cast<double>(ms) / 1000.0;
}

// pegbt's value equality for CheckBlackboard: numbers (true is 1, as in Python and in BT.CPP
// scripts) compare as numbers, anything else as text
std::optional<double> number(const std::string& text)
{
  if(text == "true")
  {
    return 1.0;
  }
  if(text == "false")
  {
    return 0.0;
  }
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if(text.empty() || end != text.c_str() + text.size())
  {
    return std::nullopt;
  }
  return value;
}

class Leaf : public BT::ActionNodeBase
{
public:
  Leaf(const std::string& name, const BT::NodeConfig& config, std::string id)
    : BT::ActionNodeBase(name, config), id_(std::move(id))
  {}

private:
  BT::NodeStatus tick() override
  {
    if(id_ == "Wait")
    {
      // RUNNING until `duration` s have passed; half a nanosecond absorbs rounding, as pegbt's
      if(status() != BT::NodeStatus::RUNNING)
      {
        started_ms_ = g_now_ms;
      }
      const double duration = getInput<double>("duration").value();
      return seconds(g_now_ms - started_ms_) >= duration - 5e-10 ? BT::NodeStatus::SUCCESS :
                                                                   BT::NodeStatus::RUNNING;
    }
    if(id_ == "Fail")
    {
      return BT::NodeStatus::FAILURE;
    }
    if(id_ == "CheckBlackboard")
    {
      const std::string key = getInput<std::string>("key").value();
      const std::string expected = getInput<std::string>("equals").value();
      auto value = getInput<std::string>(key);
      if(!value)
      {
        return BT::NodeStatus::FAILURE;  // pegbt reads an unset key as None, equal to nothing
      }
      const auto a = number(value.value()), b = number(expected);
      const bool equal = (a && b) ? *a == *b : value.value() == expected;
      return equal ? BT::NodeStatus::SUCCESS : BT::NodeStatus::FAILURE;
    }
    return BT::NodeStatus::SUCCESS;  // Succeed, and every other leaf: StandIn.succeed()
  }
  void halt() override
  {
    resetStatus();
  }

  std::string id_;
  int64_t started_ms_ = 0;
};

// ---------------------------------------------------------------------------------------------
// the models

template <typename T>
std::pair<std::string, BT::PortInfo> port(BT::PortDirection direction, const std::string& name)
{
  return BT::CreatePort<T>(direction, name);
}

std::pair<std::string, BT::PortInfo> typedPort(BT::PortDirection direction, const std::string& name,
                                               const std::string& type)
{
  if(type == "double")
    return port<double>(direction, name);
  if(type == "int")
    return port<int>(direction, name);
  if(type == "bool")
    return port<bool>(direction, name);
  if(type == "std::string")
    return port<std::string>(direction, name);
  if(type == "std::vector<double>")
    return port<std::vector<double>>(direction, name);
  if(type == "BT::AnyTypeAllowed")
    return port<BT::AnyTypeAllowed>(direction, name);
  throw std::runtime_error("unknown port type '" + type + "' in the models");
}

std::vector<BT::TreeNodeManifest> readModels(const std::string& file)
{
  std::ifstream in(file);
  if(!in)
  {
    throw std::runtime_error("cannot read " + file);
  }
  std::vector<BT::TreeNodeManifest> models;
  std::string line;
  while(std::getline(in, line))
  {
    std::istringstream words(line);
    std::string what, a, b, c;
    words >> what >> a >> b >> c;
    if(what == "node")
    {
      models.push_back({ a == "Condition" ? BT::NodeType::CONDITION : BT::NodeType::ACTION, b, {}, {} });
    }
    else if(what == "port" && !models.empty())
    {
      const auto direction = a == "in"  ? BT::PortDirection::INPUT :
                             a == "out" ? BT::PortDirection::OUTPUT :
                                          BT::PortDirection::INOUT;
      models.back().ports.insert(typedPort(direction, b, c));
    }
    else if(!what.empty())
    {
      throw std::runtime_error("bad line in " + file + ": " + line);
    }
  }
  return models;
}

// ---------------------------------------------------------------------------------------------
// the record: pegbt's stages (trees/engine/observers.py, StageRecorder) from BT.CPP's nodes

std::string json_string(const std::string& text)
{
  std::string out = "\"";
  for(const char ch : text)
  {
    if(ch == '"' || ch == '\\')
    {
      out += '\\';
      out += ch;
    }
    else if(static_cast<unsigned char>(ch) < 0x20)
    {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", ch);
      out += buffer;
    }
    else
    {
      out += ch;
    }
  }
  return out + "\"";
}

std::string json_number(double value)
{
  std::ostringstream out;
  out.precision(12);
  out << std::round(value * 1e6) / 1e6;  // pegbt's results round times to a microsecond
  return out.str();
}

struct Stage
{
  std::string path, status;
  int64_t start_ms;
  std::optional<int64_t> end_ms;
};

class StageRecorder
{
public:
  void ticked(const std::string& path, BT::NodeStatus status)
  {
    if(status != BT::NodeStatus::RUNNING && status != BT::NodeStatus::SUCCESS &&
       status != BT::NodeStatus::FAILURE)
    {
      return;  // SKIPPED: a skipped node did not start
    }
    const auto running = open_.find(path);
    if(running != open_.end())
    {
      if(status != BT::NodeStatus::RUNNING)
      {
        stages_[running->second].status = BT::toStr(status);
        stages_[running->second].end_ms = g_now_ms;
        open_.erase(running);
      }
      return;
    }
    const auto last = last_.find(path);
    if(status != BT::NodeStatus::RUNNING && last != last_.end())
    {
      Stage& stage = stages_[last->second];
      if(stage.status == BT::toStr(status) && stage.end_ms && *stage.end_ms >= previous_tick_ms_)
      {
        stage.end_ms = g_now_ms;  // a check repeated every tick with the same outcome is one stage
        return;
      }
    }
    Stage stage{ path, BT::toStr(status), g_now_ms, std::nullopt };
    if(status != BT::NodeStatus::RUNNING)
    {
      stage.end_ms = g_now_ms;
    }
    // ticks report children before their parent: list a parent before its children of this tick
    size_t index = stages_.size();
    for(size_t i = tick_start_; i < stages_.size(); ++i)
    {
      const std::string& other = stages_[i].path;
      if(other.rfind(path + "/", 0) == 0 || other.rfind(path + "@", 0) == 0)
      {
        index = i;
        break;
      }
    }
    stages_.insert(stages_.begin() + static_cast<long>(index), stage);
    for(auto* table : { &open_, &last_ })
    {
      for(auto& entry : *table)
      {
        if(entry.second >= index)
        {
          entry.second++;
        }
      }
    }
    last_[path] = index;
    if(status == BT::NodeStatus::RUNNING)
    {
      open_[path] = index;
    }
  }
  void halted(const std::string& path)
  {
    const auto running = open_.find(path);
    if(running != open_.end())
    {
      stages_[running->second].status = "INVALID";
      stages_[running->second].end_ms = g_now_ms;
      open_.erase(running);
    }
  }
  void tickEnded()
  {
    previous_tick_ms_ = g_now_ms;
    tick_start_ = stages_.size();
  }
  std::string json() const
  {
    std::string out = "[";
    for(size_t i = 0; i < stages_.size(); ++i)
    {
      const Stage& s = stages_[i];
      out += (i ? ", " : "") + std::string("{\"path\": ") + json_string(s.path) + ", \"status\": " + json_string(s.status) +
             ", \"start_s\": " + json_number(seconds(s.start_ms)) +
             ", \"end_s\": " + (s.end_ms ? json_number(seconds(*s.end_ms)) : "null") + "}";
    }
    return out + "]";
  }

private:
  std::vector<Stage> stages_;
  std::map<std::string, size_t> open_, last_;
  int64_t previous_tick_ms_ = -1;
  size_t tick_start_ = 0;
};

// ---------------------------------------------------------------------------------------------
// pegbt's paths on BT.CPP's nodes. The export names every pegbt node by the last component of
// its path; what it adds around them is unnamed (BT.CPP names it by its ID): the decorators of a
// modifier, the ReactiveSequence of a guard, the IfThenElse of a precondition and its outcome
// leaf, a switch's continuation and its AlwaysFailure, an included tree's root. A pegbt node's
// path goes on its outermost wrapper, as pegbt puts it on its outermost decorator.

bool isSwitch(const std::string& id)
{
  return id.size() == 7 && id.rfind("Switch", 0) == 0;
}

bool unnamed(const BT::TreeNode* node)
{
  return node->name() == node->registrationName();
}

// the export's ReactiveSequence/WhileDoElse of a guard or IfThenElse of a precondition: unnamed,
// its first child a condition, whose name holds '@' (which no pegbt name may)
bool isWrapper(const BT::TreeNode* node);

// the named node a chain of wrappers ends at
const BT::TreeNode* wrapped(const BT::TreeNode* node)
{
  while(true)
  {
    if(auto* decorator = dynamic_cast<const BT::DecoratorNode*>(node);
       decorator && node->type() != BT::NodeType::SUBTREE && unnamed(node))
    {
      node = decorator->child();
    }
    else if(isWrapper(node))
    {
      node = dynamic_cast<const BT::ControlNode*>(node)->children().back();
    }
    else
    {
      return node;
    }
  }
}

bool isWrapper(const BT::TreeNode* node)
{
  auto* control = dynamic_cast<const BT::ControlNode*>(node);
  if(control == nullptr || !unnamed(node) || control->children().size() < 2)
  {
    return false;
  }
  return wrapped(control->children().front())->name().find('@') != std::string::npos;
}

// a name's own path component: a SubTree the export named `parent/name` to keep BT.CPP's
// SubTree paths unique is `name` in pegbt's path
std::string component(const std::string& name)
{
  return name.substr(name.rfind('/') + 1);
}

void assignPaths(BT::TreeNode* node, const std::string& prefix, const std::string* claimed,
                 std::map<const BT::TreeNode*, std::string>& paths)
{
  const std::string& id = node->registrationName();
  std::string own;
  if(claimed != nullptr)
  {
    own = *claimed;  // an outer wrapper holds this pegbt node's path
  }
  else if(unnamed(node) && (id == "AlwaysSuccess" || id == "AlwaysFailure"))
  {
    return;  // an outcome the export added
  }
  else if(unnamed(node) && isSwitch(id))
  {
    own = prefix;  // a switch's continuation: its cases are the switch's own
  }
  else
  {
    own = prefix + "/" + component(wrapped(node)->name());
    paths[node] = own;
  }
  const std::string parent = own.substr(0, own.rfind('/'));
  if(auto* decorator = dynamic_cast<BT::DecoratorNode*>(node))
  {
    // a SubTree's child is the included tree's root, which is the include's pegbt node
    const bool chained = node->type() == BT::NodeType::SUBTREE || unnamed(node);
    if(decorator->child() != nullptr)
    {
      assignPaths(decorator->child(), chained ? parent : own, chained ? &own : nullptr, paths);
    }
  }
  else if(auto* control = dynamic_cast<BT::ControlNode*>(node))
  {
    const bool wrapper = isWrapper(node);
    const auto& children = control->children();
    for(size_t i = 0; i < children.size(); ++i)
    {
      const bool inner = wrapper && i + 1 == children.size();
      // a guard's or precondition's condition sits beside the node it guards
      assignPaths(children[i], wrapper ? parent : own, inner ? &own : nullptr, paths);
    }
  }
}

// ---------------------------------------------------------------------------------------------

struct Options
{
  int64_t period_ms = 8;
  int64_t time_limit_ms = 60000;
  bool load_only = false;
};

void registerModels(BT::BehaviorTreeFactory& factory, const std::string& models_file)
{
  for(const auto& manifest : readModels(models_file))
  {
    const std::string id = manifest.registration_ID;
    factory.registerBuilder(manifest, [id](const std::string& name, const BT::NodeConfig& config) {
      return std::make_unique<Leaf>(name, config, id);
    });
  }
}

std::string run(const std::string& xml, const Options& options)
{
  const std::string models = xml.substr(0, xml.rfind('.')) + ".models";
  std::string out = "{\"file\": " + json_string(xml);
  BT::BehaviorTreeFactory factory;
  // BT.CPP's own substitution rules build every Timeout and Delay of the tree as these copies
  factory.registerNodeType<SimTimeout>("SimTimeout");
  factory.registerNodeType<SimDelay>("SimDelay");
  factory.addSubstitutionRule("Timeout", "SimTimeout");
  factory.addSubstitutionRule("Delay", "SimDelay");
  g_queues.clear();
  BT::Tree tree;
  try
  {
    registerModels(factory, models);
    tree = factory.createTreeFromFile(std::filesystem::absolute(xml));  // its main_tree_to_execute
  }
  catch(const std::exception& error)
  {
    return out + ", \"load\": " + json_string(error.what()) + "}";
  }
  out += ", \"load\": \"ok\"";
  if(options.load_only)
  {
    return out + "}";
  }

  std::map<const BT::TreeNode*, std::string> paths;
  assignPaths(tree.rootNode(), "", nullptr, paths);
  StageRecorder recorder;
  std::vector<BT::TreeNode::StatusChangeSubscriber> subscriptions;
  for(auto& [node, path] : paths)
  {
    auto* mutable_node = const_cast<BT::TreeNode*>(node);
    const std::string node_path = path;
    mutable_node->setPostTickFunction([&recorder, node_path](BT::TreeNode&, BT::NodeStatus status) {
      recorder.ticked(node_path, status);
      return BT::NodeStatus::IDLE;  // no override
    });
    subscriptions.push_back(mutable_node->subscribeToStatusChange(
        [&recorder, node_path](BT::TimePoint, const BT::TreeNode&, BT::NodeStatus previous, BT::NodeStatus now) {
          if(previous == BT::NodeStatus::RUNNING && now == BT::NodeStatus::IDLE)
          {
            recorder.halted(node_path);  // a running node its parent (or a timer) halted
          }
        }));
  }

  std::string tree_status = "RUNNING", error, stop_reason;
  int64_t tick = 0;
  while(true)
  {
    g_now_ms = tick * options.period_ms;
    for(auto* queue : g_queues)
    {
      queue->fireDue();
    }
    BT::NodeStatus status = BT::NodeStatus::IDLE;
    try
    {
      status = tree.tickOnce();
    }
    catch(const std::exception& exception)
    {
      error = exception.what();
      recorder.tickEnded();
      break;
    }
    recorder.tickEnded();
    if(status != BT::NodeStatus::RUNNING)
    {
      tree_status = BT::toStr(status);
      break;
    }
    ++tick;
    if((tick * options.period_ms) >= options.time_limit_ms)
    {
      g_now_ms = tick * options.period_ms;
      stop_reason = "time limit";
      tree.haltTree();
      recorder.tickEnded();
      break;
    }
  }
  out += ", \"tree_status\": " + json_string(error.empty() ? tree_status : "ERROR");
  out += ", \"sim_time_s\": " + json_number(seconds(g_now_ms));
  out += ", \"error\": " + json_string(error);
  out += ", \"stop\": " + json_string(stop_reason);
  out += ", \"stages\": " + recorder.json();
  std::vector<std::string> known;
  for(const auto& entry : paths)
  {
    known.push_back(entry.second);
  }
  std::sort(known.begin(), known.end());
  out += ", \"paths\": [";
  for(size_t i = 0; i < known.size(); ++i)
  {
    out += (i ? ", " : "") + json_string(known[i]);
  }
  out += "]";
  return out + "}";
}

}  // namespace

int main(int argc, char** argv)
{
  Options options;
  std::vector<std::string> files;
  for(int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if(arg == "--period-ms" && i + 1 < argc)
      options.period_ms = std::atoll(argv[++i]);
    else if(arg == "--time-limit-ms" && i + 1 < argc)
      options.time_limit_ms = std::atoll(argv[++i]);
    else if(arg == "--load-only")
      options.load_only = true;
    else if(arg.rfind("--", 0) == 0)
    {
      std::cerr << "pegbt_btcpp_runner: unknown option " << arg << "\n";
      return 2;
    }
    else
      files.push_back(arg);
  }
  if(files.empty() || options.period_ms <= 0)
  {
    std::cerr << "usage: pegbt_btcpp_runner [--period-ms 8] [--time-limit-ms 60000] [--load-only] TREE.xml...\n";
    return 2;
  }
  for(const auto& file : files)
  {
    std::cout << run(file, options) << std::endl;
  }
  return 0;
}
