// SdlGraph -> #declare'd functions under POV-Ray 3.7's limits. POV-Ray functions have no
// local variables, so a value used more than once is bound by a call: the body computed so
// far ends in a call of the next function of a chain, passing every value still needed as a
// parameter (x, y, z first). Values used once are inlined. A body also ends when its nesting
// depth or size passes the limits; the chain's length is the call depth POV-Ray sees.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "hfx/povray.h"
#include "sdl_value.h"

namespace hfx::pov {

std::string sdl_number(double v) {
  if (std::isnan(v)) return "0";
  if (std::isinf(v)) return v > 0 ? "1e300" : "(-1e300)";
  if (v == 0) return "0";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // Shortest text that reads back exactly.
  for (int p = 1; p <= 17; ++p) {
    char b2[40];
    std::snprintf(b2, sizeof b2, "%.*g", p, v);
    if (std::strtod(b2, nullptr) == v) {
      std::snprintf(buf, sizeof buf, "%s", b2);
      break;
    }
  }
  std::string s = buf;
  return v < 0 ? "(" + s + ")" : s;
}

std::string sdl_rename_params(const std::string& P, const std::string& params, const std::string& body,
                              std::string* renamed_params) {
  // Parameter names must be undeclared identifiers in the user's scene too: prefix them.
  std::vector<std::string> names;
  for (size_t i = 0; i <= params.size();) {
    size_t c = params.find(',', i);
    names.push_back(params.substr(i, c == std::string::npos ? std::string::npos : c - i));
    if (c == std::string::npos) break;
    i = c + 1;
  }
  auto rename = [&](const std::string& text) {
    std::string out;
    for (size_t i = 0; i < text.size();) {
      if (std::isalpha(static_cast<unsigned char>(text[i])) || text[i] == '_') {
        size_t j = i;
        while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
        std::string id = text.substr(i, j - i);
        bool is_param = std::find(names.begin(), names.end(), id) != names.end();
        out += is_param ? P + "_" + id : id;
        i = j;
      } else {
        out += text[i++];
      }
    }
    return out;
  };
  *renamed_params = rename(params);
  return rename(body);
}

std::string sdl_helpers(const std::string& P) {
  // Each helper takes its operands as parameters, so none is evaluated twice. Values where
  // hfx reports an error follow kernels.h (the include masks such points with the error flag).
  const std::string e = "1e-06";
  std::string s;
  auto def = [&](const std::string& name, const std::string& params, const std::string& body) {
    std::string ps;
    std::string b = sdl_rename_params(P, params, body, &ps);
    for (size_t p = b.find('@'); p != std::string::npos; p = b.find('@', p + P.size())) b.replace(p, 1, P);
    s += "#declare " + P + "__" + name + " = function(" + ps + ") { " + b + " }\n";
  };
  // The ops written as helper calls (sdl::kernel_helper): their kernels over a, b.
  std::map<std::string, std::string> kernel_bodies;
  auto kernel_def = [&](Op op) {
    kernel_bodies[sdl::kernel_helper(op)] = sdl::kernel_helper_body(op);
    def(sdl::kernel_helper(op), op_info(op).arity == 1 ? "a" : "a,b", sdl::kernel_helper_body(op));
  };
  kernel_def(Op::Square);
  kernel_def(Op::Union);
  kernel_def(Op::Inter);
  kernel_def(Op::Diff);
  def("div", "a,b", "select(abs(b)-" + e + ",0,a/b)");
  def("divraw", "a,b", "select(-abs(b),a/b,0)");
  def("log", "a", "select(a,0,0,ln(a))");
  def("logd", "a", "select(a,0,0,log(a))");
  def("tan", "a", "select(abs(cos(a))-" + e + ",0,tan(a))");
  def("asin", "a", "select(1-abs(a),0,asin(a))");
  def("acos", "a", "select(1-abs(a),0,acos(a))");
  kernel_def(Op::Frac);
  def("mod1", "p,d", "select(-abs(d),mod(p,d),0)");
  kernel_def(Op::Mod);
  def("powi", "a,k", "select(abs(a)-" + e + ",0,pow(a,k))");
  def("powinv", "a,k", "select(abs(a)-" + e + ",0,1/pow(a,k))");
  def("powf", "a,b", "select(abs(a)-" + e + ",0,select(a,0,exp(b*ln(a))))");
  def("pow1", "a,b,k", "select(b-floor(b)-" + e + ",select(b,1/pow(a,k),pow(a,k)),select(a,0,exp(b*ln(a))))");
  def("pow", "a,b", "select(abs(a)-" + e + ",0," + P + "__pow1(a,b,floor(abs(b)+0.5)))");
  def("powerr", "a,b", "select(abs(a)-" + e + ",(b<=" + e + "),(b-floor(b)>=" + e + ")*(a<0))");
  def("powraw", "a,b", "select(a,select(-abs(b-floor(b)),0,pow(a,b)),select(b,0,pow(a,b)),pow(a,b))");
  def("gradient1", "v,c1,c2,lo,d", "c1+(c2-c1)*select(-abs(d),min(max((v-lo)/d,0),1),(v>=lo))");
  def("gradient", "v,c1,c2,lo,hi", P + "__gradient1(v,c1,c2,lo,hi-lo)");
  def("wave1", "t,lo,hi", "lo+t*(hi-lo)");
  def("wave", "v,c1,c2,f", P + "__wave1(0.5*(1+sin(f*v)),min(c1,c2),max(c1,c2))");
  def("clamp01", "a", "min(max(a,0),1)");
  for (int i = 0; i < kOpCount; ++i) {  // every kernel helper defined; ops sharing one, one body
    const Op op = static_cast<Op>(i);
    const char* h = sdl::kernel_helper(op);
    if (h && kernel_bodies[h] != sdl::kernel_helper_body(op))
      throw PovError(std::string("internal: op '") + op_info(op).name + "' differs from its SDL helper " + h);
  }
  // The sRGB-family decoding curve (OCIO ExponentWithLinear, moncurve: gamma g, offset o):
  // ((v + o)/(1 + o))^g above the break o/(g - 1), v * slope below (negatives too).
  return s;
}

namespace {

struct Text {
  std::string s;
  int depth = 0;
  long cost = 0;
};

struct Stage {
  std::vector<int> bound;  // nodes passed as parameters (after the coordinates)
  std::string body;
};

class Splitter {
 public:
  Splitter(const SdlGraph& g, const std::string& name, const std::string& prefix,
           const std::vector<std::string>& params, const SdlLimits& lim)
      : g_(g), name_(name), prefix_(prefix), params_(params), lim_(lim) {}

  SdlCode run(int root, const std::string& wrap) {
    const int n = static_cast<int>(g_.nodes.size());
    std::vector<char> need(n, 0);
    std::vector<int> stack;
    auto mark = [&](int r) {
      if (r >= 0 && !need[r]) {
        need[r] = 1;
        stack.push_back(r);
      }
    };
    const bool uses_err = wrap.find("$E") != std::string::npos && g_.err >= 0;
    mark(root);
    if (uses_err) mark(g_.err);
    while (!stack.empty()) {
      int i = stack.back();
      stack.pop_back();
      for (int a : g_.nodes[i].args) mark(a);
    }
    uses_.assign(n, 0);
    for (int i = 0; i < n; ++i)
      if (need[i])
        for (int a : g_.nodes[i].args) ++uses_[a];
    ++uses_[root];
    if (uses_err) ++uses_[g_.err];
    remaining_ = uses_;
    for (int i = 0; i < n; ++i) {
      if (!need[i] || g_.nodes[i].kind != SdlNode::Expr) continue;
      visit(i);
    }
    // The last body: the wrap around the root (and the error flag).
    std::string body = wrap;
    auto final_text = [&](int r) {
      auto it = pending_.find(r);
      if (it != pending_.end()) return it->second.s;
      return leaf(r).s;
    };
    std::string rt = final_text(root);
    std::string et = uses_err ? final_text(g_.err) : "0";
    body = substitute(body, "$0", rt);
    body = substitute(body, "$E", et);
    stages_.push_back({bound_, body});
    if (static_cast<int>(stages_.size()) > lim_.max_chain)
      throw PovError("the model needs a chain of " + std::to_string(stages_.size()) +
                     " nested POV-Ray functions (POV-Ray allows about 1,000 nested calls); use --mode df3");
    SdlCode out;
    // Callees first: the last stage is declared first.
    for (int k = static_cast<int>(stages_.size()) - 1; k >= 0; --k) {
      std::string sig;
      for (const std::string& p : params_) sig += (sig.empty() ? "" : ",") + p;
      for (size_t j = 0; j < stages_[k].bound.size(); ++j) sig += "," + param_name(j);
      out.text += "#declare " + stage_name(k) + " = function(" + sig + ") {\n  " + stages_[k].body + "\n}\n";
    }
    out.functions = static_cast<int>(stages_.size());
    out.chain = static_cast<int>(stages_.size());
    out.operations = operations_;
    return out;
  }

 private:
  const SdlGraph& g_;
  std::string name_, prefix_;
  std::vector<std::string> params_;
  SdlLimits lim_;
  std::vector<int> uses_, remaining_;
  std::vector<int> bound_;
  std::map<int, int> bound_index_;
  std::map<int, Text> pending_;
  std::vector<Stage> stages_;
  long operations_ = 0;

  std::string stage_name(int k) const { return k == 0 ? name_ : name_ + "__" + std::to_string(k); }
  std::string param_name(size_t j) const { return name_ + "_v" + std::to_string(j); }

  static std::string substitute(std::string s, const std::string& key, const std::string& with) {
    size_t p = s.find(key);
    if (p != std::string::npos) s.replace(p, key.size(), with);
    return s;
  }

  Text leaf(int i) const {
    const SdlNode& nd = g_.nodes[i];
    if (nd.kind == SdlNode::Const) return {sdl_number(nd.value), 0, 0};
    if (nd.kind == SdlNode::Input) {
      if (nd.input < static_cast<int>(params_.size())) return {params_[nd.input], 0, 0};
      return {"0", 0, 0};
    }
    auto it = bound_index_.find(i);
    if (it != bound_index_.end()) return {param_name(it->second), 0, 0};
    throw PovError("internal: SDL value " + std::to_string(i) + " is neither bound nor pending");
  }

  // Ends the current body with a call of the next function, binding every live value.
  void cut() {
    if (pending_.empty()) return;
    std::vector<int> next;
    std::string args;
    for (const std::string& p : params_) args += (args.empty() ? "" : ",") + p;
    for (int b : bound_)
      if (remaining_[b] > 0) {
        next.push_back(b);
        args += "," + leaf(b).s;
      }
    for (auto& [i, t] : pending_) {
      next.push_back(i);
      args += "," + t.s;
    }
    if (static_cast<int>(next.size() + params_.size()) > lim_.max_params)
      throw PovError("the model keeps " + std::to_string(next.size()) +
                     " values alive at once, more than a POV-Ray function's " + std::to_string(lim_.max_params) +
                     " parameters allow; use --mode df3");
    const int k = static_cast<int>(stages_.size());
    stages_.push_back({bound_, stage_name(k + 1) + "(" + args + ")"});
    if (static_cast<int>(stages_.size()) > lim_.max_chain)
      throw PovError("the model needs a chain of more than " + std::to_string(lim_.max_chain) +
                     " nested POV-Ray functions (POV-Ray allows about 1,000 nested calls); use --mode df3");
    bound_ = next;
    bound_index_.clear();
    for (size_t j = 0; j < bound_.size(); ++j) bound_index_[bound_[j]] = static_cast<int>(j);
    pending_.clear();
  }

  void visit(int i) {
    const SdlNode& nd = g_.nodes[i];
    // A value used more than once must be a parameter before anyone reads it.
    for (int a : nd.args)
      if (pending_.count(a) && uses_[a] > 1) {
        cut();
        break;
      }
    std::string s = nd.tmpl;
    int depth = 0;
    long cost = 1;
    for (size_t j = 0; j < nd.args.size(); ++j) {
      int a = nd.args[j];
      Text t;
      auto it = pending_.find(a);
      if (it != pending_.end()) {
        t = std::move(it->second);
        pending_.erase(it);
      } else {
        t = leaf(a);
      }
      --remaining_[a];
      depth = std::max(depth, t.depth);
      cost += t.cost;
      std::string key = "$" + std::to_string(j);
      size_t p = s.find(key);
      if (p != std::string::npos) s.replace(p, key.size(), t.s);
    }
    for (size_t p = s.find('@'); p != std::string::npos; p = s.find('@', p + prefix_.size())) s.replace(p, 1, prefix_);
    operations_ += 1;
    pending_[i] = {std::move(s), depth + 1, cost};
    if (depth + 1 >= lim_.max_depth || cost >= lim_.max_cost) cut();
  }
};

}  // namespace

SdlCode emit_functions(const SdlGraph& graph, int root, const std::string& name, const std::string& prefix,
                       const std::vector<std::string>& params, const std::string& wrap, const SdlLimits& limits) {
  return Splitter(graph, name, prefix, params, limits).run(root, wrap);
}

}  // namespace hfx::pov
