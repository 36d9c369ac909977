"""One C++ program over every shipped header for the section 19.6-19.7 functions
(ik_numeric, sigma_min, sigma_min_estimate, dls_variable, manipulability_gradient,
joint_limit_gradient, dls_nullspace, dls_task, dls_priority, wrist_weight,
clik_step, jacobian_dot_qdot): compiled once per run (conftest.cpp_differential)
and read by test_clik, test_sigma, test_redundancy, test_task and
test_acceleration, each line tagged with what it holds."""

from __future__ import annotations

import math
import subprocess
from pathlib import Path

import numpy as np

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

# ik <robot> <k> <status> <q...>: ik_numeric of fk(q*), q*_j = 0.3 sin(1.7 k + 0.9 j), default
# options; ikn: the same with closed_form false (damped Newton alone)
IK = """    for (int k = 0; k < 20; ++k) {{
        {r}::Joints<double> q;
        for (int j = 0; j < {n}; ++j) {{
            q(j) = 0.3 * std::sin(1.7 * k + 0.9 * j);
        }}
        for (int mode = 0; mode < 2; ++mode) {{
            {r}::IkOptions<double> options;
            options.closed_form = options.closed_form && mode == 0;
            const auto result = {r}::ik_numeric<double>({r}::fk<double>(q), nullptr, options);
            std::printf("%s {r} %d %d", mode == 0 ? "ik" : "ikn", k, result.status);
            for (int j = 0; j < {n}; ++j) {{
                std::printf(" %.17g", result.q(j));
            }}
            std::printf("\\n");
        }}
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


# task <robot> <k> <dls_task(q, v, rows k, W)...> <dls_priority(q, v, (position, orientation) & IK_ROWS, 0.1)...>
#   <clik_step(q, fk(q + 0.05), 0, 2, 3, 0.01, dls, 0.1, quat, rows k)...> <dls(q, 30 v, 0.1)...>
#   (interleaved by joint) [<wrist_weight(q, 0.05, 0.1, 0.2) 36>]
# at q_j = 0.4 sin(0.9 k + 0.5 j) + 0.1, v_i = sin(k + i), rows k = 1 + (7 k mod 63),
# W_ij = [i == j] + 0.1 cos(1 + i + 2 j + k), as task_inputs() below
TASK = """    for (int k = 0; k < 10; ++k) {{
        {r}::Joints<double> q, q1;
        Eigen::Matrix<double, 6, 1> v;
        Eigen::Matrix<double, 6, 6> W;
        for (int j = 0; j < {n}; ++j) {{
            q(j) = 0.4 * std::sin(0.9 * k + 0.5 * j) + 0.1;
            q1(j) = q(j) + 0.05;
        }}
        for (int i = 0; i < 6; ++i) {{
            v(i) = std::sin(k + i);
            for (int j = 0; j < 6; ++j) {{
                W(i, j) = (i == j ? 1.0 : 0.0) + 0.1 * std::cos(1.0 + i + 2.0 * j + k);
            }}
        }}
        const unsigned rows = 1u + unsigned(7 * k % 63);
        const {r}::Joints<double> a = {r}::dls_task<double>(q, v, rows, &W, 0.1);
        const {r}::Joints<double> b = {r}::dls_priority<double>(q, v, {r}::ROWS_POSITION & {r}::IK_ROWS,
                                                                {r}::ROWS_ORIENTATION & {r}::IK_ROWS, 0.1);
        const {r}::Joints<double> c = {r}::clik_step<double>(q, {r}::fk<double>(q1), {r}::Twist<double>::Zero(),
                                                             2.0, 3.0, 0.01, {r}::Inverse::dls, 0.1,
                                                             {r}::OrientError::quat, rows);
        const {r}::Joints<double> d = {r}::dls<double>(q, 30.0 * v, 0.1);     // past the speed limits, if any
        std::printf("task {r} %d", k);
        for (int j = 0; j < {n}; ++j) {{
            std::printf(" %.17g %.17g %.17g %.17g", a(j), b(j), c(j), d(j));
        }}
{wrist}        std::printf("\\n");
    }}"""

# jdot <robot> <k> <jacobian_dot_qdot(q, qdot) 6> at q_j = 0.5 sin(0.7 k + 0.3 j), qdot_j = cos(1.1 k + 0.4 j)
JDOT = """    for (int k = 0; k < 10; ++k) {{
        {r}::Joints<double> q, qdot;
        for (int j = 0; j < {n}; ++j) {{
            q(j) = 0.5 * std::sin(0.7 * k + 0.3 * j);
            qdot(j) = std::cos(1.1 * k + 0.4 * j);
        }}
        const Eigen::Matrix<double, 6, 1> a = {r}::jacobian_dot_qdot<double>(q, qdot);
        std::printf("jdot {r} %d %.17g %.17g %.17g %.17g %.17g %.17g\\n", k, a(0), a(1), a(2), a(3), a(4), a(5));
    }}"""

WRIST = """        const Eigen::Matrix<double, 6, 6> Ww = {r}::wrist_weight<double>(q, 0.05, 0.1, 0.2);
        for (int i = 0; i < 36; ++i) {{
            std::printf(" %.17g", Ww(i / 6, i % 6));
        }}
"""


def task_inputs(k: int, n: int):
    """The TASK snippet's q, q1, v, W and rows at k."""
    q = np.array([0.4 * math.sin(0.9 * k + 0.5 * j) + 0.1 for j in range(n)])
    v = np.array([math.sin(k + i) for i in range(6)])
    W = np.array([[(i == j) + 0.1 * math.cos(1.0 + i + 2.0 * j + k) for j in range(6)] for i in range(6)])
    return q, q + 0.05, v, W, 1 + (7 * k) % 63


def tagged(output, tag: str, shipped, count: int):
    """(path, k, values) of every `tag` line of the program's output, robot by robot;
    asserts `count` lines per robot."""
    selected = [r[1:] for r in output if r[0] == tag]
    assert len(selected) == count * len(shipped), (tag, len(selected))
    for path in shipped:
        for row in selected:
            if row[0] == path.stem:
                yield path, int(row[1]), [float(v) for v in row[2:]]


def rows(generated: Path, robots: dict[str, int], work: Path, wrists: dict[str, bool]) -> list[list[str]]:
    """robots: name -> joints; wrists: name -> has wrist_weight. The program's output,
    one list of fields a line."""
    includes = "\n".join(f'#include "{name}.hpp"' for name in robots)
    calls = "\n".join(snippet.format(r=name, n=n, wrist=WRIST.format(r=name) if wrists.get(name) else "")
                      for name, n in robots.items() for snippet in (IK, SIGMA, REDUNDANCY, TASK, JDOT))
    program = compile_cpp(work / "differential.cpp", PROGRAM.format(includes=includes, calls=calls),
                          [generated / name for name in robots], work / "differential", shared=False)
    out = subprocess.run([str(program)], capture_output=True, text=True, check=True).stdout
    return [line.split() for line in out.split("\n") if line]
