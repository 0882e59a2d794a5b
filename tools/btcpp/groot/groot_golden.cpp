// What BehaviorTree.CPP's own FileLogger2 and Groot2Publisher produce for one exported tree and
// one sequence of status transitions (tools/btcpp/groot/Makefile, `make golden`).
//
//   groot_golden CASE_DIR OUT_DIR PORT
//
// CASE_DIR holds tree.xml (a `pegbt export`) and case.json (make_case.py): the leaf models to
// register, the transitions (BT.CPP node path, previous and new status, simulated microseconds),
// blackboard values and the requests to send. OUT_DIR receives episode.btlog, builtin_models.xml
// (the models of a bare factory) and replies/<label>.bin, each reply's frames as
// u32 count, then per frame u32 length and bytes (little-endian).
//
// The transitions are fed to the loggers' callback() directly: the loggers' encoding is under test
// here, not BT.CPP's tick semantics, so pegbt's sequence goes through BT.CPP's own code unchanged.

#include <behaviortree_cpp/bt_factory.h>
#include <behaviortree_cpp/contrib/json.hpp>
#include <behaviortree_cpp/loggers/bt_file_logger_v2.h>
#include <behaviortree_cpp/loggers/groot2_publisher.h>
#include <behaviortree_cpp/xml_parsing.h>

#include <zmq_addon.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace
{
std::string readFile(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  if(!in)
  {
    throw std::runtime_error("cannot read " + path.string());
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeFile(const fs::path& path, const std::string& data)
{
  std::ofstream out(path, std::ios::binary);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  if(!out)
  {
    throw std::runtime_error("cannot write " + path.string());
  }
}

template <typename T>
std::pair<std::string, BT::PortInfo> typedPort(BT::PortDirection direction, const json& port)
{
  auto out = BT::CreatePort<T>(direction, port.at("name").get<std::string>(),
                               port.value("description", std::string()));
  if(port.contains("default") && !port.at("default").is_null())
  {
    // the string as the XML writes it: BT.CPP keeps a string default's text verbatim
    out.second.setDefaultValue(port.at("default").get<std::string>());
  }
  return out;
}

// One port of a <TreeNodesModel> entry, with the C++ type its `type` attribute names.
std::pair<std::string, BT::PortInfo> makePort(const json& port)
{
  static const std::map<std::string, BT::PortDirection> directions = {
    { "input_port", BT::PortDirection::INPUT },
    { "output_port", BT::PortDirection::OUTPUT },
    { "inout_port", BT::PortDirection::INOUT }
  };
  const auto direction = directions.at(port.at("direction").get<std::string>());
  const auto type = port.at("type").get<std::string>();
  if(type == "double")
  {
    return typedPort<double>(direction, port);
  }
  if(type == "int")
  {
    return typedPort<int>(direction, port);
  }
  if(type == "bool")
  {
    return typedPort<bool>(direction, port);
  }
  if(type == "std::string")
  {
    return typedPort<std::string>(direction, port);
  }
  if(type == "std::vector<double>")
  {
    return typedPort<std::vector<double>>(direction, port);
  }
  if(type == "BT::AnyTypeAllowed")
  {
    return typedPort<BT::AnyTypeAllowed>(direction, port);
  }
  throw std::runtime_error("no C++ type for port type " + type);
}

void setEntry(BT::Blackboard& board, const std::string& key, const json& value)
{
  if(value.is_boolean())
  {
    board.set(key, value.get<bool>());
  }
  else if(value.is_number_integer())
  {
    board.set(key, value.get<int>());
  }
  else if(value.is_number())
  {
    board.set(key, value.get<double>());
  }
  else if(value.is_string())
  {
    board.set(key, value.get<std::string>());
  }
  else if(value.is_array())
  {
    board.set(key, value.get<std::vector<double>>());
  }
  else
  {
    throw std::runtime_error("no C++ type for the value of " + key);
  }
}

zmq::message_t frame(const json& part)
{
  if(part.contains("hex"))
  {
    const auto hex = part.at("hex").get<std::string>();
    std::string bytes;
    for(size_t i = 0; i + 1 < hex.size(); i += 2)
    {
      bytes.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
    }
    return zmq::message_t(bytes.data(), bytes.size());
  }
  const auto text = part.at("text").get<std::string>();
  return zmq::message_t(text.data(), text.size());
}

std::string framesFile(zmq::multipart_t& reply)
{
  std::string out;
  auto put = [&out](uint32_t value) {
    out.append(reinterpret_cast<const char*>(&value), 4);  // little-endian hosts only
  };
  put(static_cast<uint32_t>(reply.size()));
  for(auto& part : reply)
  {
    put(static_cast<uint32_t>(part.size()));
    out.append(part.data<char>(), part.size());
  }
  return out;
}
}  // namespace

int main(int argc, char** argv)
{
  if(argc != 4)
  {
    std::cerr << "usage: groot_golden CASE_DIR OUT_DIR PORT\n";
    return 2;
  }
  const fs::path case_dir = argv[1];
  const fs::path out_dir = argv[2];
  const unsigned port = static_cast<unsigned>(std::stoul(argv[3]));
  try
  {
    const json spec = json::parse(readFile(case_dir / "case.json"));
    fs::create_directories(out_dir / "replies");

    writeFile(out_dir / "builtin_models.xml",
              BT::writeTreeNodesModelXML(BT::BehaviorTreeFactory(), true));

    BT::BehaviorTreeFactory factory;
    for(const auto& model : spec.at("models"))
    {
      BT::PortsList ports;
      for(const auto& port : model.at("ports"))
      {
        ports.insert(makePort(port));
      }
      const auto id = model.at("id").get<std::string>();
      auto succeed = [](BT::TreeNode&) { return BT::NodeStatus::SUCCESS; };
      if(model.at("kind").get<std::string>() == "Condition")
      {
        factory.registerSimpleCondition(id, succeed, ports);
      }
      else
      {
        factory.registerSimpleAction(id, succeed, ports);
      }
    }
    factory.registerBehaviorTreeFromFile(case_dir / "tree.xml");
    auto tree = factory.createTree(spec.at("main_tree").get<std::string>());

    std::map<std::string, const BT::TreeNode*> by_path;
    for(const auto& subtree : tree.subtrees)
    {
      for(const auto& node : subtree->nodes)
      {
        by_path[node->fullPath()] = node.get();
      }
    }
    for(const auto& [name, entries] : spec.at("blackboard").items())
    {
      for(const auto& subtree : tree.subtrees)
      {
        const auto& shown = subtree->instance_name.empty() ? subtree->tree_ID : subtree->instance_name;
        if(shown == name)
        {
          for(const auto& [key, value] : entries.items())
          {
            setEntry(*subtree->blackboard, key, value);
          }
        }
      }
    }

    const auto btlog = out_dir / "episode.btlog";
    auto logger = std::make_unique<BT::FileLogger2>(tree, btlog);
    BT::Groot2Publisher publisher(tree, port);

    zmq::context_t context;
    zmq::socket_t client(context, ZMQ_REQ);
    client.set(zmq::sockopt::rcvtimeo, 2000);
    client.set(zmq::sockopt::linger, 0);
    client.connect("tcp://127.0.0.1:" + std::to_string(port));
    auto ask = [&](const json& request) {
      zmq::multipart_t message;
      for(const auto& part : request.at("parts"))
      {
        message.add(frame(part));
      }
      message.send(client);
      zmq::multipart_t reply;
      if(!reply.recv(client))
      {
        throw std::runtime_error("no reply to " + request.at("label").get<std::string>());
      }
      writeFile(out_dir / "replies" / (request.at("label").get<std::string>() + ".bin"),
                framesFile(reply));
    };

    const auto& requests = spec.at("requests");
    for(const auto& request : requests.at("before"))
    {
      ask(request);
    }
    for(const auto& step : spec.at("transitions"))
    {
      const auto path = step.at("path").get<std::string>();
      const auto it = by_path.find(path);
      if(it == by_path.end())
      {
        throw std::runtime_error("no node with path " + path);
      }
      const auto ts = BT::Duration(std::chrono::microseconds(step.at("t_us").get<int64_t>()));
      const auto prev = static_cast<BT::NodeStatus>(step.at("prev").get<int>());
      const auto next = static_cast<BT::NodeStatus>(step.at("new").get<int>());
      // through the base class: Groot2Publisher declares its override private
      for(BT::StatusChangeLogger* sink : { static_cast<BT::StatusChangeLogger*>(logger.get()),
                                           static_cast<BT::StatusChangeLogger*>(&publisher) })
      {
        sink->callback(ts, *it->second, prev, next);
      }
    }
    for(const auto& request : requests.at("after"))
    {
      ask(request);
    }
    logger.reset();  // joins the writer thread: the file is complete
  }
  catch(const std::exception& ex)
  {
    std::cerr << "groot_golden: " << ex.what() << "\n";
    return 1;
  }
  return 0;
}
