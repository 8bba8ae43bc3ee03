// The Python module tpsmooth._tpsmooth: splines and passes as numpy arrays,
// reading and writing every format, smoothing with its certificate,
// the figures of a path and its feed plan. Errors become Python exceptions
// whose text is "FILE:LINE:COL: message" where the error has a place.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "tpsmooth/analysis/metrics.hpp"
#include "tpsmooth/curvature/curvature.hpp"
#include "tpsmooth/error.hpp"
#include "tpsmooth/feed/planner.hpp"
#include "tpsmooth/io/format.hpp"
#include "tpsmooth/smooth/job.hpp"
#include "tpsmooth/smooth/smooth.hpp"

namespace py = pybind11;
using namespace tpsmooth;

namespace {

py::array_t<double> to_array(const std::vector<double>& v) {
    py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

py::array_t<double> points_array(const std::vector<Vec3>& points) {
    py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
    auto m = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < points.size(); ++i)
        for (int k = 0; k < 3; ++k) m(static_cast<py::ssize_t>(i), k) = points[i][k];
    return a;
}

// N x 2 or N x 3 rows of x, y[, z]: the spline's dimension follows the columns.
BSpline spline_from(int degree, const py::array_t<double, py::array::c_style | py::array::forcecast>& knots,
                    const py::array_t<double, py::array::c_style | py::array::forcecast>& points) {
    if (points.ndim() != 2 || (points.shape(1) != 2 && points.shape(1) != 3))
        throw InvalidArgument("control_points of shape (N, 2) or (N, 3), expected x, y[, z] rows");
    if (knots.ndim() != 1) throw InvalidArgument("knots of shape (M,), expected one row of knots");
    const auto p = points.unchecked<2>();
    std::vector<Vec3> cps(static_cast<std::size_t>(points.shape(0)));
    for (py::ssize_t i = 0; i < points.shape(0); ++i)
        cps[static_cast<std::size_t>(i)] = {p(i, 0), p(i, 1), points.shape(1) == 3 ? p(i, 2) : 0.0};
    std::vector<double> k(knots.data(), knots.data() + knots.shape(0));
    return BSpline(degree, std::move(k), std::move(cps), static_cast<int>(points.shape(1)));
}

io::Format format_of(const std::string& path, const std::optional<std::string>& format) {
    return io::format_for(path, format, "format");
}

std::optional<smooth::Method> method_of(const std::optional<std::string>& name) {
    if (!name) return std::nullopt;
    const auto m = smooth::method_from_name(*name);
    if (!m) throw InvalidArgument("method '" + *name + "', expected 'paper' or 'optimal'");
    return m;
}

py::dict metrics_dict(const analysis::PathMetrics& m) {
    py::dict d;
    d["length"] = m.length;
    d["curvature_avg"] = m.curvature_avg;
    d["curvature_max"] = m.curvature_max;
    d["time"] = m.time;
    d["feedrate_avg"] = m.feedrate_avg;
    d["vlim_min"] = m.vlim_min;
    d["vlim_min_s"] = m.vlim_min_s;
    return d;
}

feed::FeedLimits limits_of(double feed, double accel, double jerk) {
    feed::FeedLimits l{feed, accel, jerk};
    feed::validate(l);
    return l;
}

// Python's exception classes, one per kind of tpsmooth::Error.
struct Exceptions {
    py::object error, invalid_argument, parse_error, io_error, unsupported;
};
Exceptions* exceptions = nullptr;

}  // namespace

PYBIND11_MODULE(_tpsmooth, m) {
    m.doc() = "Smoothing CNC tool paths inside a tolerance band, with a proof that they stay inside";

    static Exceptions ex;
    ex.error = py::exception<Error>(m, "Error", PyExc_ValueError);
    ex.invalid_argument = py::exception<InvalidArgument>(m, "InvalidArgument", ex.error.ptr());
    ex.parse_error = py::exception<ParseError>(m, "ParseError", ex.error.ptr());
    ex.io_error = py::exception<IoError>(m, "IoError", ex.error.ptr());
    ex.unsupported = py::exception<Unsupported>(m, "Unsupported", ex.error.ptr());
    exceptions = &ex;
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const Error& e) {
            const std::string text = e.where().empty() ? e.what() : e.where() + ": " + e.what();
            const py::object& kind = dynamic_cast<const ParseError*>(&e)        ? exceptions->parse_error
                                     : dynamic_cast<const IoError*>(&e)         ? exceptions->io_error
                                     : dynamic_cast<const Unsupported*>(&e)     ? exceptions->unsupported
                                     : dynamic_cast<const InvalidArgument*>(&e) ? exceptions->invalid_argument
                                                                                : exceptions->error;
            PyErr_SetString(kind.ptr(), text.c_str());
        }
    });

    py::class_<BSpline>(m, "Spline", "A B-spline path in millimetres (2-D or 3-D)")
        .def(py::init(&spline_from), py::arg("degree"), py::arg("knots"), py::arg("control_points"),
             "A spline of `degree` from its knot vector and its (N, 2) or (N, 3) control points")
        .def_property_readonly("degree", &BSpline::degree)
        .def_property_readonly("dimension", &BSpline::dimension)
        .def_property_readonly("knots", [](const BSpline& s) { return to_array(s.knots()); },
                               "The knot vector, a new array")
        .def_property_readonly("control_points", [](const BSpline& s) { return points_array(s.control_points()); },
                               "The control points as an (N, 3) array, a new array")
        .def("__call__", [](const BSpline& s, double t) { const Vec3 p = s.eval(t); return py::make_tuple(p.x(), p.y(), p.z()); },
             py::arg("t"), "The point at parameter t")
        .def_property_readonly("t_min", &BSpline::t_min)
        .def_property_readonly("t_max", &BSpline::t_max)
        .def("__repr__", [](const BSpline& s) {
            return "<tpsmooth.Spline degree " + std::to_string(s.degree()) + ", " + std::to_string(s.size()) +
                   " control points>";
        });

    py::class_<io::Pass>(m, "Pass", "One feed pass of a program: its path and, for G-code, the path as programmed")
        .def_readonly("path", &io::Pass::path)
        .def_readonly("programmed", &io::Pass::programmed, "G-code G1 runs: the polyline as programmed; else None")
        .def_readonly("first_line", &io::Pass::source_line, "Its first input line (1-based; 0: none)")
        .def_readonly("last_line", &io::Pass::source_line_end);

    py::class_<io::Program>(m, "Program", "The passes of a file")
        .def_readonly("passes", &io::Program::passes);

    m.def(
        "read",
        [](const std::string& path, std::optional<std::string> format) {
            return io::read_program(path, format_of(path, format));
        },
        py::arg("path"), py::arg("format") = py::none(),
        "Reads a G-code, DXF, JSON or CSV file (format from the extension unless given) into its passes");

    m.def(
        "write",
        [](const std::string& path, const std::vector<BSpline>& paths, std::optional<std::string> format) {
            io::Program program;
            for (const BSpline& p : paths) program.passes.emplace_back(p);
            io::write_program(path, program, format_of(path, format));
        },
        py::arg("path"), py::arg("paths"), py::arg("format") = py::none(),
        "Writes splines as the passes of a file in any format tpsmooth writes (atomically)");

    py::class_<smooth::SmoothResult>(m, "SmoothResult", "A smoothed path and its certificate")
        .def_readonly("path", &smooth::SmoothResult::path)
        .def_readonly("iterations", &smooth::SmoothResult::iterations)
        .def_readonly("deviation_certified", &smooth::SmoothResult::deviation_certified,
                      "Proven bound of the distance from the input (mm), at most the tolerance")
        .def_readonly("deviation_sampled", &smooth::SmoothResult::deviation_sampled)
        .def_readonly("curvature_avg_before", &smooth::SmoothResult::curvature_avg_before)
        .def_readonly("curvature_avg_after", &smooth::SmoothResult::curvature_avg_after)
        .def_readonly("reverted", &smooth::SmoothResult::reverted)
        .def_readonly("note", &smooth::SmoothResult::note);

    m.def(
        "smooth",
        [](const BSpline& path, double tolerance, const std::string& method, int max_iterations) {
            smooth::JobRequest q;
            q.smooth.tolerance = tolerance;
            q.smooth.max_iterations = max_iterations;
            q.method = method_of(method);
            q.input = io::Format::json;
            q.output = io::Format::json;
            const smooth::JobSettings s = smooth::settle_job(q);  // the command's defaults for a path
            py::gil_scoped_release unlocked;
            return smooth::smooth_path(path, s.method, s.program.smooth);
        },
        py::arg("path"), py::arg("tolerance"), py::arg("method") = "paper", py::arg("max_iterations") = 1000,
        "Smooths a path within `tolerance` mm (paper or optimal method), as `tpsmooth smooth` does a "
        "spline file; releases the GIL");

    m.def(
        "smooth_file",
        [](const std::string& input, const std::string& output, double tolerance) {
            smooth::JobRequest q;
            q.smooth.tolerance = tolerance;
            q.machine = feed::Machine{};
            const smooth::GcodeJobResult r = [&] {
                py::gil_scoped_release unlocked;
                return smooth::smooth_gcode_file(input, output, smooth::gcode_job(smooth::settle_job(q)));
            }();
            py::dict d;
            d["passes"] = r.passes.size();
            d["before"] = r.time->before.motion;
            d["after"] = r.time->after.motion;
            d["motion_lines_before"] = r.time->motion_lines_before;
            d["motion_lines_after"] = r.time->motion_lines_after;
            d["kept_whole"] = r.kept_whole;
            d["corners_rounded"] = r.corners_rounded;
            return d;
        },
        py::arg("input"), py::arg("output"), py::arg("tolerance"),
        "Smooths a G-code program file to file as `tpsmooth smooth IN -o OUT -R tolerance` does (LinuxCNC at "
        "400 mm/s and 4000 mm/s^2 judges); returns the program's times on that model (s) and its motion lines");

    m.def(
        "analyze",
        [](const BSpline& path, double feed, double accel, double jerk) {
            return metrics_dict(analysis::measure(path, {.limits = limits_of(feed, accel, jerk)}));
        },
        py::arg("path"), py::arg("feed") = 400.0, py::arg("accel") = 4000.0, py::arg("jerk") = 20000.0,
        "Length (mm), curvature average and maximum (1/mm), machining time (s) by the S-curve planner, average "
        "feedrate and the smallest velocity limit (mm/s)");

    m.def(
        "curvature",
        [](const BSpline& path, const py::array_t<double, py::array::c_style | py::array::forcecast>& t) {
            py::array_t<double> k(t.size());
            const double* in = t.data();
            double* out = k.mutable_data();
            for (py::ssize_t i = 0; i < t.size(); ++i) out[i] = curvature(path, in[i]);
            return k;
        },
        py::arg("path"), py::arg("t"), "The curvature (1/mm) at each parameter of the array t");

    m.def(
        "plan",
        [](const BSpline& path, double feed, double accel, double jerk, double dt) {
            const feed::PlanResult r = feed::plan(path, limits_of(feed, accel, jerk));
            const std::vector<feed::ProfileSample> samples = r.plan.sample(dt);
            std::vector<double> t, s, v, a;
            for (const feed::ProfileSample& x : samples) {
                t.push_back(x.t);
                s.push_back(x.state.s);
                v.push_back(x.state.v);
                a.push_back(x.state.a);
            }
            py::dict d;
            d["time"] = r.time;
            d["length"] = r.length;
            d["t"] = to_array(t);
            d["s"] = to_array(s);
            d["v"] = to_array(v);
            d["a"] = to_array(a);
            d["vlim_s"] = to_array(r.vlim.s);
            d["vlim"] = to_array(r.vlim.vlim);
            return d;
        },
        py::arg("path"), py::arg("feed") = 400.0, py::arg("accel") = 4000.0, py::arg("jerk") = 20000.0,
        py::arg("dt") = 0.001,
        "The S-curve feed plan: its time (s) and the profile sampled every dt (t, s, v, a arrays) beside the "
        "velocity limit curve (vlim_s, vlim)");
}
