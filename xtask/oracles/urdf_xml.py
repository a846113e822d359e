"""What the oracles read from a URDF's XML themselves, independently of every loader."""

import xml.etree.ElementTree as ET


def mimic_map(urdf_path):
    """joint name -> (actuated name, multiplier, offset), from the XML alone."""
    root = ET.parse(urdf_path).getroot()
    direct = {}
    movable = set()
    for joint in root.findall("joint"):
        name, kind = joint.get("name"), joint.get("type")
        if kind == "fixed":
            continue
        movable.add(name)
        m = joint.find("mimic")
        if m is not None:
            direct[name] = (m.get("joint"), float(m.get("multiplier", 1.0)), float(m.get("offset", 0.0)))
    resolved = {}

    def resolve(name, seen=()):
        if name in resolved:
            return resolved[name]
        if name not in direct:
            resolved[name] = (name, 1.0, 0.0)
            return resolved[name]
        assert name not in seen, f"mimic cycle through {name}"
        source, m, o = direct[name]
        a, m2, o2 = resolve(source, seen + (name,))
        resolved[name] = (a, m * m2, m * o2 + o)
        return resolved[name]

    return {name: resolve(name) for name in movable}
