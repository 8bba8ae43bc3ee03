#pragma once
// A random program of the RS274NGC language the reader follows, drawn from
// any source of choices (a seeded generator in the tests, the fuzzer's bytes
// in tests/fuzz): parameter settings, expressions with operators and
// functions, a subroutine called with arguments, while / repeat / do loops,
// if / elseif / else, G91 stretches and arcs in G17, G18 and G19.

#include <functional>
#include <sstream>
#include <string>

namespace tpsmooth::test {

// `pick(n)`: a whole number in [0, n); `uniform(a, b)`: a number in [a, b].
struct Choices {
    std::function<int(int)> pick;
    std::function<double(double, double)> uniform;
};

inline std::string random_program(const Choices& c, int statements = 14) {
    auto num = [](double v) {
        std::ostringstream s;
        s.precision(6);
        s << std::fixed << v;
        return s.str();
    };
    const char* fns[] = {"ABS", "SIN", "COS", "FIX", "FUP", "ROUND"};
    const char* ops[] = {"+", "-", "*"};
    // An expression of value within a few units, from #1-#3 and #<a>.
    auto expr = [&](int depth, auto&& self) -> std::string {
        switch (depth > 2 ? 0 : c.pick(6)) {
            case 0: return num(c.uniform(-5, 5));
            case 1: return std::string("#") + std::to_string(1 + c.pick(3));
            case 2: return "#<a>";
            case 3: return std::string(fns[c.pick(6)]) + "[" + self(depth + 1, self) + "]";
            case 4: return "[" + self(depth + 1, self) + " " + ops[c.pick(3)] + " " + self(depth + 1, self) + "]";
            default: return "[" + self(depth + 1, self) + " MOD 3]";
        }
    };
    auto e = [&] { return "[" + expr(0, expr) + "]"; };
    std::ostringstream p;
    p << "G21 G90 G17 F600\nG0 X0 Y0 Z0\n";
    p << "#1 = " << num(c.uniform(-3, 3)) << "\n#2 = " << num(c.uniform(-3, 3))
      << "\n#3 = [#1 * 2 - #2]\n#<a> = [SQRT[ABS[#1]] + 1]\n";
    p << "#<_g> = ATAN[#2]/[#1 + 10]\n";
    p << "o100 sub\n  G1 X[#1 + 1] Y[#2 - 1] Z[#<_g> / 100]\n  #<t> = [#1 ** 2]\n  G1 X[#1 + #<t> / 10] Y#2\no100 endsub\n";
    for (int k = 0; k < statements; ++k) {
        const std::string id = std::to_string(200 + k);  // LinuxCNC: one block per label
        switch (c.pick(9)) {
            case 0: p << "G1 X" << e() << " Y" << e() << "\n"; break;
            case 1: p << "#" << 1 + c.pick(3) << " = " << e() << " G1 X" << e() << "\n"; break;
            case 2: p << "o100 call " << e() << " " << e() << "\n"; break;
            case 3:
                p << "#10 = 0\no" << id << " while [#10 LT " << 1 + c.pick(3) << "]\n  G1 X[#10 + "
                  << num(c.uniform(0, 2)) << "] Y" << e() << "\n  #10 = [#10 + 1]\no" << id << " endwhile\n";
                break;
            case 4:
                p << "o" << id << " repeat [" << 1 + c.pick(3) << "]\n  G91 G1 X" << num(c.uniform(-1, 1)) << " Y"
                  << num(c.uniform(-1, 1)) << "\n  G90\no" << id << " endrepeat\n";
                break;
            case 5:
                p << "o" << id << " if [#1 GT #2]\n  G1 X" << e() << "\no" << id << " elseif [#1 EQ #2]\n  G1 Y1\no"
                  << id << " else\n  G1 Y" << e() << "\no" << id << " endif\n";
                break;
            case 6: {  // an arc in a random plane, centre form, ending on its circle
                const int plane = c.pick(3);
                const double r = c.uniform(0.5, 3), a = c.uniform(0.3, 2.5);
                const char* names[] = {"G17", "G18", "G19"};
                const char* first[] = {"X", "Z", "Y"};
                const char* second[] = {"Y", "X", "Z"};
                const char* off1[] = {"I", "K", "J"};
                const char* off2[] = {"J", "I", "K"};
                const char* var1[] = {"x", "z", "y"};
                const char* var2[] = {"y", "x", "z"};
                // From the current point: the centre r along the first axis, the end at angle a from it.
                p << names[plane] << "\n#20 = #<_" << var1[plane] << ">\n#21 = #<_" << var2[plane] << ">\n";
                p << (c.pick(2) ? "G2 " : "G3 ") << first[plane] << "[#20 + " << num(r) << " - " << num(r)
                  << " * COS[" << num(a * 57.29577951308232) << "]] " << second[plane] << "[#21 - " << num(r)
                  << " * SIN[" << num(a * 57.29577951308232) << "]] " << off1[plane] << num(r) << " " << off2[plane]
                  << "0\nG17\n";
                break;
            }
            case 7:
                p << "o" << id << " do\n  G1 X" << e() << "\n  #3 = [#3 + 1]\no" << id << " while [#3 LT "
                  << num(c.uniform(-2, 4)) << "]\n";
                break;
            default: p << "G0 X" << e() << " Y" << e() << " Z[" << num(c.uniform(0, 2)) << "]\n"; break;
        }
    }
    p << "M2\n";
    return p.str();
}

}  // namespace tpsmooth::test
