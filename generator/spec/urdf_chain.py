"""The serial chain of a URDF's tree that `kinegen import` turns into DH rows."""

from __future__ import annotations

from ..errors import SpecError
from . import urdf_source
from .load import MAX_JOINTS


class Chain:
    """The serial chain base -> tip of a URDF's tree."""

    def __init__(self, robot: urdf_source.UrdfRobot, base: str | None, tip: str | None):
        self.robot = robot
        fail = self.fail
        parent_joint = {}
        for joint in robot.joints:
            if joint.child in parent_joint:
                raise fail(f"link '{joint.child}' has two parents (joints "
                           f"'{parent_joint[joint.child].name}' and '{joint.name}'): a URDF is a tree",
                           joint.line, joint.name, "child")
            parent_joint[joint.child] = joint
        children: dict[str, list] = {link: [] for link in robot.links}
        for joint in robot.joints:
            children[joint.parent].append(joint)
        roots = [link for link in robot.links if link not in parent_joint]
        reached, stack = set(roots), list(roots)
        while stack:
            for joint in children[stack.pop()]:
                if joint.child not in reached:
                    reached.add(joint.child)
                    stack.append(joint.child)
        cyclic = [j for j in robot.joints if j.child not in reached]
        if cyclic:
            raise fail(f"joint '{cyclic[0].name}' is on a cycle of links (a URDF is a tree)",
                       cyclic[0].line, cyclic[0].name)
        if base is None:
            if len(roots) != 1:
                raise fail(f"the URDF has {len(roots)} root links ({', '.join(roots)}): "
                           f"choose one with --base")
            base = roots[0]
        self.known(base, "--base")
        if tip is None:
            below, stack = [], [base]
            while stack:
                link = stack.pop()
                stack += [j.child for j in children[link]]
                if not children[link]:
                    below.append(link)
            if len(below) != 1:
                raise fail(f"{len(below)} leaf links below '{base}' ({', '.join(sorted(below))}): "
                           f"choose the tip with --tip")
            tip = below[0]
        self.known(tip, "--tip")

        def to_root(link):
            out = []
            while link in parent_joint:
                out.append(parent_joint[link])
                link = parent_joint[link].parent
            return out

        down, up = to_root(tip), to_root(base)
        shared = {j.name for j in down} & {j.name for j in up}
        down = [j for j in down if j.name not in shared][::-1]
        # A base that is a fixed child of the chain (ROS-Industrial's `base`, the
        # controller's frame, under `base_link`): climbed through its fixed joints.
        self.up = [j for j in up if j.name not in shared]
        moving_up = [j for j in self.up if j.type != "fixed"]
        if moving_up:
            raise fail(f"the tip '{tip}' is not below the base '{base}' (from the base the "
                       f"chain would climb through the moving joint '{moving_up[0].name}')",
                       field="--tip")
        self.base, self.tip = base, tip
        self.joints = down
        on_path = {j.name for j in self.joints + self.up}
        links = [base] + [j.parent for j in self.up] + [j.child for j in self.joints]
        self.ignored = sorted({j.name for link in links for j in children[link]
                               if j.name not in on_path})
        for joint in self.joints:
            if joint.type in ("floating", "planar"):
                raise fail(f"a {joint.type} joint is not a DH joint (one axis): only revolute, "
                           f"continuous, prismatic and fixed joints can be imported",
                           joint.line, joint.name, "type")
            if joint.mimic is not None:
                raise fail("mimic joints are not supported (a mimic joint is not an independent "
                           "DH variable): make it fixed or remove the <mimic>", joint.mimic,
                           joint.name, "mimic")
        moving = sum(j.type != "fixed" for j in self.joints)
        if moving > MAX_JOINTS:
            raise fail(f"the chain from '{base}' to '{tip}' has {moving} moving joints; at most "
                       f"{MAX_JOINTS} are supported")
        if not moving:
            raise fail(f"no revolute, continuous or prismatic joint between '{base}' and '{tip}'")

    def fail(self, message, line=None, joint=None, field=None) -> SpecError:
        return SpecError(message, file=self.robot.path, line=line, joint=joint, field=field)

    def known(self, link: str, option: str) -> None:
        if link not in self.robot.links:
            close = sorted(self.robot.links)
            raise self.fail(f"no link '{link}' in the URDF (links: {', '.join(close)})",
                            field=option)

