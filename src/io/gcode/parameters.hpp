#pragma once
// RS274NGC parameters as LinuxCNC 2.9 keeps them: numbered #1-#5601, named
// globals #<_name> and named locals #<name> of the current call level, and
// #1-#30 saved and restored around every subroutine call.
//
// Every value carries whether it is known when the program is read: probe
// results, the machine's stored offsets and tool data are known only when
// it runs, and so is anything computed from them.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tpsmooth::io::detail {

struct Value {
    double number = 0.0;
    bool runtime = false;  // known only when the program runs
};

inline Value combine(double number, const Value& a, const Value& b) { return {number, a.runtime || b.runtime}; }

class Parameters {
public:
    static constexpr int count = 5602;      // LinuxCNC's RS274NGC_MAX_PARAMETERS
    static constexpr int max_call_depth = 10;  // LinuxCNC's subroutine nesting limit

    Parameters();

    // Parameters the reader computes (the current position #5420-#5428,
    // #<_x>, #<_metric>, ...): nullopt when it does not provide `number` / `name`.
    std::function<std::optional<Value>(int)> computed_number;
    std::function<std::optional<Value>(const std::string&)> computed_name;

    Value number(int n) const;
    void set_number(int n, Value v);
    // Named parameters, lower case without spaces: nullopt when not defined.
    std::optional<Value> named(const std::string& name) const;
    void set_named(const std::string& name, Value v);
    static bool is_global(const std::string& name) { return !name.empty() && name.front() == '_'; }

    // A subroutine call: #1-#30 saved, `args` into #1.., a new scope of named locals.
    void call(const std::vector<Value>& args);
    // Its return: #1-#30 and the caller's locals back.
    void leave();
    int call_level() const { return static_cast<int>(frames_.size()); }

    // Every parameter becomes known only at run time (control flow the reader cannot follow).
    void forget_all();

private:
    struct Frame {
        std::vector<Value> saved;  // #1-#30 of the caller
        std::map<std::string, Value> locals;
    };
    std::vector<Value> numbered_;
    std::map<std::string, Value> globals_;
    std::map<std::string, Value> main_locals_;
    std::vector<Frame> frames_;
};

}  // namespace tpsmooth::io::detail
