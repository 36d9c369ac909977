"""One C++ program over every shipped header for the section 19.6-19.7 functions
(ik_numeric, sigma_min, sigma_min_estimate, dls_variable, manipulability_gradient,
joint_limit_gradient, dls_nullspace): compiled once per run
(conftest.cpp_differential) and read by test_clik and test_sigma, each line tagged
with what it holds."""

from __future__ import annotations

import subprocess
from pathlib import Path

from helpers import compile_cpp

PROGRAM = """#include <cmath>
#include <cstdio>
{includes}

int main()
{{
{calls}
    return 0;
}}
"""

# ik <robot> <k> <status> <q...>: ik_numeric of fk(q*), q*_j = 0.3 sin(1.7 k + 0.9 j)
IK = """    for (int k = 0; k < 20; ++k) {{
        {r}::Joints<double> q;
        for (int j = 0; j < {n}; ++j) {{
            q(j) = 0.3 * std::sin(1.7 * k + 0.9 * j);
        }}
        const auto result = {r}::ik_numeric<double>({r}::fk<double>(q));
        std::printf("ik {r} %d %d", k, result.status);
        for (int j = 0; j < {n}; ++j) {{
            std::printf(" %.17g", result.q(j));
        }}
        std::printf("\\n");
    }}"""

# sigma <robot> <k> <sigma_min> <estimate after 30 steps> <dls_variable damping> <its qdot_0>
# at q_j = 0.4 sin(1.3 k + 0.7 j), damping 0.01, eps 0.2, damping_max 0.1, v = ones
SIGMA = """    for (int k = 0; k < 10; ++k) {{
        {r}::Joints<double> q;
        for (int j = 0; j < {n}; ++j) {{
            q(j) = 0.4 * std::sin(1.3 * k + 0.7 * j);
        }}
        {r}::SigmaState<double> state;
        double estimate = 0, damping = 0;
        for (int s = 0; s < 30; ++s) {{
            estimate = {r}::sigma_min_estimate<double>(q, 0.01, state);
        }}
        const Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Ones();
        const {r}::Joints<double> qdot = {r}::dls_variable<double>(q, v, 0.2, 0.1, &damping);
        std::printf("sigma {r} %d %.17g %.17g %.17g %.17g\\n", k, {r}::sigma_min<double>(q), estimate, damping,
                    qdot(0));
    }}"""


# redundancy <robot> <k> <status> <g...> <joint-limit g...> <dls_nullspace(q, ones, 0.1, that g)...>
# at q_j = 0.4 sin(1.1 k + 0.6 j) + 0.2
REDUNDANCY = """    for (int k = 0; k < 10; ++k) {{
        {r}::Joints<double> q;
        for (int j = 0; j < {n}; ++j) {{
            q(j) = 0.4 * std::sin(1.1 * k + 0.6 * j) + 0.2;
        }}
        bool ok = false;
        const {r}::Joints<double> g = {r}::manipulability_gradient<double>(q, &ok);
        const {r}::Joints<double> h = {r}::joint_limit_gradient<double>(q);
        const {r}::Joints<double> qdot = {r}::dls_nullspace<double>(q, Eigen::Matrix<double, 6, 1>::Ones(), 0.1, h);
        std::printf("redundancy {r} %d %d", k, ok ? 0 : -1);
        for (int j = 0; j < {n}; ++j) {{
            std::printf(" %.17g", g(j));
        }}
        for (int j = 0; j < {n}; ++j) {{
            std::printf(" %.17g", h(j));
        }}
        for (int j = 0; j < {n}; ++j) {{
            std::printf(" %.17g", qdot(j));
        }}
        std::printf("\\n");
    }}"""


def rows(generated: Path, robots: dict[str, int], work: Path) -> list[list[str]]:
    """robots: name -> joints. The program's output, one list of fields a line."""
    includes = "\n".join(f'#include "{name}.hpp"' for name in robots)
    calls = "\n".join(snippet.format(r=name, n=n) for name, n in robots.items() for snippet in (IK, SIGMA, REDUNDANCY))
    program = compile_cpp(work / "differential.cpp", PROGRAM.format(includes=includes, calls=calls),
                          [generated / name for name in robots], work / "differential", shared=False)
    out = subprocess.run([str(program)], capture_output=True, text=True, check=True).stdout
    return [line.split() for line in out.split("\n") if line]
