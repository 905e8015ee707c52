#!/usr/bin/env python3
"""Writes vdtest's own OpenDRIVE roads (roads/*.xodr) from their segment
lists: each geometry record's stated start is the previous record's end,
computed with mpmath to 30 digits (spirals: the Fresnel-type integral by
mpmath.quad), so the files chain to well below 1e-9 m and 1e-12 rad.

    python3 roads/mkroads.py        # rewrites roads/*.xodr

Needs mpmath (Debian python3-mpmath)."""
import os
import mpmath as mp

mp.mp.dps = 30
HERE = os.path.dirname(os.path.abspath(__file__))


def f17(x):
    return "%.17g" % float(x)


def chain(x0, y0, h0, segs):
    """segs: (kind, length, k0, k1) -> records (s, x, y, hdg, kind, L, k0, k1)"""
    x, y, h, s = mp.mpf(x0), mp.mpf(y0), mp.mpf(h0), mp.mpf(0)
    out = []
    for kind, L, k0, k1 in segs:
        L, k0, k1 = mp.mpf(L), mp.mpf(k0), mp.mpf(k1)
        out.append((s, x, y, h, kind, L, k0, k1))
        dk = (k1 - k0) / L
        ph = lambda u: h + k0 * u + dk * u * u / 2
        if kind == "line":
            x, y = x + L * mp.cos(h), y + L * mp.sin(h)
        else:
            x = x + mp.quad(lambda u: mp.cos(ph(u)), [0, L])
            y = y + mp.quad(lambda u: mp.sin(ph(u)), [0, L])
        h = ph(L)
        s = s + L
    return out, (s, x, y, h)


def geometry(recs):
    lines = []
    for s, x, y, h, kind, L, k0, k1 in recs:
        if kind == "line":
            inner = "<line/>"
        elif kind == "arc":
            inner = '<arc curvature="%s"/>' % f17(k0)
        else:
            inner = '<spiral curvStart="%s" curvEnd="%s"/>' % (f17(k0), f17(k1))
        lines.append('      <geometry s="%s" x="%s" y="%s" hdg="%s" length="%s">%s</geometry>'
                     % (f17(s), f17(x), f17(y), f17(h), f17(L), inner))
    return "\n".join(lines)


def hermite(points):
    """(s, z, dz) knots -> cubic records a b c d from each knot"""
    recs = []
    for (s0, z0, d0), (s1, z1, d1) in zip(points, points[1:]):
        L = s1 - s0
        c = (3 * (z1 - z0) / L - 2 * d0 - d1) / L
        d = (d0 + d1 - 2 * (z1 - z0) / L) / (L * L)
        recs.append((s0, z0, d0, c, d))
    s_last, z_last, d_last = points[-1]
    recs.append((s_last, z_last, d_last, 0.0, 0.0))
    return recs


def polys(tag, recs, sname="s", indent="      "):
    return "\n".join('%s<%s %s="%s" a="%s" b="%s" c="%s" d="%s"/>'
                     % (indent, tag, sname, f17(s), f17(a), f17(b), f17(c), f17(d))
                     for s, a, b, c, d in recs)


HEAD = """<?xml version="1.0" encoding="UTF-8"?>
<!-- %s
     Written by roads/mkroads.py (vdtest): do not edit by hand. -->
<OpenDRIVE>
  <header revMajor="1" revMinor="6" name="%s" version="1" date="2026-12-18" vendor="vdtest"/>
"""

PAIR_SEGS = [("line", 100, 0, 0), ("spiral", 50, 0, 0.01), ("arc", 60, 0.01, 0.01),
             ("spiral", 50, 0.01, 0), ("line", 80, 0, 0), ("spiral", 40, 0, -0.0125),
             ("arc", 40, -0.0125, -0.0125), ("spiral", 40, -0.0125, 0), ("line", 150, 0, 0)]


def pair():
    recs, (L, _, _, _) = chain(0, 0, 0, PAIR_SEGS)
    return (HEAD % ("The course of tests/data/road/pair-yaml.yaml as OpenDRIVE: one 7 m "
                    "driving lane whose centre is the reference line (laneOffset 3.5 m).",
                    "pair-course")
            + '  <road name="pair" length="%s" id="1" junction="-1">\n' % f17(L)
            + "    <planView>\n" + geometry(recs) + "\n    </planView>\n"
            + "    <lanes>\n"
            + '      <laneOffset s="0" a="3.5" b="0" c="0" d="0"/>\n'
            + '      <laneSection s="0">\n'
            + '        <center><lane id="0" type="none" level="false"/></center>\n'
            + '        <right>\n          <lane id="-1" type="driving" level="false">\n'
            + '            <width sOffset="0" a="7" b="0" c="0" d="0"/>\n'
            + '            <material sOffset="0" friction="0.9" surface="asphalt"/>\n'
            + "          </lane>\n        </right>\n"
            + "      </laneSection>\n    </lanes>\n  </road>\n</OpenDRIVE>\n")


# the country road: a straight, a left-hander R 200 m and a right-hander
# R 150 m, each entered and left by clothoids, then a gentle S as a
# paramPoly3 (a cubic of arc length written by another tool would look so)
COUNTRY_SEGS = [("line", 150, 0, 0), ("spiral", 60, 0, 1 / 200), ("arc", 120, 1 / 200, 1 / 200),
                ("spiral", 60, 1 / 200, 0), ("line", 100, 0, 0), ("spiral", 50, 0, -1 / 150),
                ("arc", 80, -1 / 150, -1 / 150), ("spiral", 50, -1 / 150, 0), ("line", 130, 0, 0)]
PP_LEN = 120.0
PP = (0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.2e-3, -6.0e-6)  # aU bU cU dU aV bV cV dV (p in metres)


def superelevation(recs):
    """-0.04 rad (left side lower) in the left-hander, +0.04 in the
    right-hander, ramped linearly along the clothoids"""
    out, th = [], 0.0
    for s, x, y, h, kind, L, k0, k1 in recs:
        s, L = float(s), float(L)
        if kind == "spiral":
            t1 = -0.04 if (k0 + k1) > 0 else 0.04
            t1 = t1 if k1 != 0 else 0.0
            out.append((s, th, (t1 - th) / L, 0.0, 0.0))
            th = t1
        else:
            out.append((s, th, 0.0, 0.0, 0.0))
    return out


def lanes_country():
    drive = ('            <width sOffset="0" a="3.25" b="0" c="0" d="0"/>\n'
             '            <material sOffset="0" friction="0.95" surface="asphalt"/>\n')
    shoulder = ('            <width sOffset="0" a="0.75" b="0" c="0" d="0"/>\n'
                '            <width sOffset="100" a="0.75" b="0" c="%s" d="%s"/>\n'
                '            <width sOffset="200" a="1.25" b="0" c="0" d="0"/>\n'
                '            <material sOffset="0" friction="0.6" surface="gravel"/>\n')
    # the shoulders widen from 0.75 to 1.25 m over 100 m from s = 600 m (a
    # cubic with zero slope at both ends), then keep 1.25 m: the cubic alone
    # would go on to a negative width past s = 750 m
    c, d = 3 * 0.5 / 100**2, -2 * 0.5 / 100**3
    sh1 = shoulder % (f17(c), f17(d))
    return ("    <lanes>\n"
            '      <laneSection s="0">\n'
            '        <left>\n'
            '          <lane id="2" type="shoulder" level="false">\n'
            '            <width sOffset="0" a="0.75" b="0" c="0" d="0"/>\n'
            '            <material sOffset="0" friction="0.6" surface="gravel"/>\n'
            '          </lane>\n'
            '          <lane id="1" type="driving" level="false">\n' + drive + '          </lane>\n'
            '        </left>\n'
            '        <center><lane id="0" type="none" level="false"/></center>\n'
            '        <right>\n'
            '          <lane id="-1" type="driving" level="false">\n' + drive + '          </lane>\n'
            '          <lane id="-2" type="shoulder" level="false">\n'
            '            <width sOffset="0" a="0.75" b="0" c="0" d="0"/>\n'
            '            <material sOffset="0" friction="0.6" surface="gravel"/>\n'
            '          </lane>\n'
            '        </right>\n'
            '      </laneSection>\n'
            '      <laneSection s="500">\n'
            '        <left>\n'
            '          <lane id="2" type="shoulder" level="false">\n' + sh1 + '          </lane>\n'
            '          <lane id="1" type="driving" level="false">\n' + drive + '          </lane>\n'
            '        </left>\n'
            '        <center><lane id="0" type="none" level="false"/></center>\n'
            '        <right>\n'
            '          <lane id="-1" type="driving" level="false">\n' + drive + '          </lane>\n'
            '          <lane id="-2" type="shoulder" level="false">\n' + sh1 + '          </lane>\n'
            '        </right>\n'
            '      </laneSection>\n'
            "    </lanes>\n")


def country():
    recs, (s_pp, x, y, h) = chain(0, 0, 0, COUNTRY_SEGS)
    L = float(s_pp) + PP_LEN
    pp = ('      <geometry s="%s" x="%s" y="%s" hdg="%s" length="%s">'
          '<paramPoly3 aU="%s" bU="%s" cU="%s" dU="%s" aV="%s" bV="%s" cV="%s" dV="%s" '
          'pRange="arcLength"/></geometry>'
          % ((f17(s_pp), f17(x), f17(y), f17(h), f17(PP_LEN)) + tuple(f17(v) for v in PP)))
    elev = hermite([(0.0, 0.0, 0.0), (250.0, 5.0, 0.03), (520.0, 9.0, -0.01),
                    (760.0, 3.0, -0.02), (L, 1.0, 0.0)])
    sup = superelevation(recs) + [(float(s_pp), 0.0, 0.0, 0.0, 0.0)]
    return (HEAD % ("A country road, vdtest's own: 920 m, two 3.25 m driving lanes and "
                    "gravel shoulders, clothoids into and out of a left-hander (R 200 m) "
                    "and a right-hander (R 150 m), a paramPoly3 S at the end, a hill "
                    "(elevation 0 -> 9 -> 1 m) and 0.04 rad superelevation in the curves.",
                    "country-road")
            + '  <road name="country road" length="%s" id="10" junction="-1">\n' % f17(L)
            + '    <link/>\n'
            + "    <planView>\n" + geometry(recs) + "\n" + pp + "\n    </planView>\n"
            + "    <elevationProfile>\n" + polys("elevation", elev) + "\n    </elevationProfile>\n"
            + "    <lateralProfile>\n" + polys("superelevation", sup) + "\n    </lateralProfile>\n"
            + lanes_country()
            + "  </road>\n</OpenDRIVE>\n")


def lanes_2x35(pred=None, succ=None):
    """lane 1 and lane -1, 3.5 m driving, lane links to the same ids"""
    def link(i):
        p = '<predecessor id="%d"/>' % i if pred else ""
        q = '<successor id="%d"/>' % (succ * i) if succ else ""
        return "<link>%s%s</link>" % (p, q) if (p or q) else ""
    return ("    <lanes>\n      <laneSection s=\"0\">\n"
            '        <left><lane id="1" type="driving" level="false">%s'
            '<width sOffset="0" a="3.5" b="0" c="0" d="0"/></lane></left>\n'
            '        <center><lane id="0" type="none" level="false"/></center>\n'
            '        <right><lane id="-1" type="driving" level="false">%s'
            '<width sOffset="0" a="3.5" b="0" c="0" d="0"/></lane></right>\n'
            "      </laneSection>\n    </lanes>\n") % (link(1), link(-1))


def route():
    """road 1 (a straight) -> junction 100's connecting road 2 (R 100 m,
    50 m) -> road 3, entered at its end (driven against its s)"""
    k, L2, L3 = mp.mpf("0.01"), mp.mpf(50), mp.mpf(80)
    px, py, ph = 100 + mp.sin(k * L2) / k, (1 - mp.cos(k * L2)) / k, k * L2
    h3 = ph - mp.pi
    sx, sy = px - L3 * mp.cos(h3), py - L3 * mp.sin(h3)
    g = '      <geometry s="0" x="%s" y="%s" hdg="%s" length="%s">%s</geometry>\n'
    return (HEAD % ("Three roads for tests/unit/test_odr.c's route: road 1, junction 100's "
                    "connecting road 2, road 3 entered at its end.", "route")
            + '  <road name="a" length="100" id="1" junction="-1">\n'
            + '    <link><successor elementType="junction" elementId="100"/></link>\n'
            + "    <planView>\n" + g % (0, 0, 0, 100, "<line/>") + "    </planView>\n"
            + lanes_2x35() + "  </road>\n"
            + '  <road name="b" length="50" id="2" junction="100">\n'
            + '    <link><predecessor elementType="road" elementId="1" contactPoint="end"/>'
              '<successor elementType="road" elementId="3" contactPoint="end"/></link>\n'
            + "    <planView>\n" + g % (100, 0, 0, 50, '<arc curvature="0.01"/>')
            + "    </planView>\n" + lanes_2x35(pred=True, succ=-1) + "  </road>\n"
            + '  <road name="c" length="80" id="3" junction="-1">\n'
            + '    <link><successor elementType="junction" elementId="100"/></link>\n'
            + "    <planView>\n" + g % (f17(sx), f17(sy), f17(h3), 80, "<line/>")
            + "    </planView>\n" + lanes_2x35() + "  </road>\n"
            + '  <junction id="100" name="j"><connection id="0" incomingRoad="1" '
              'connectingRoad="2" contactPoint="start"/></junction>\n'
            + "</OpenDRIVE>\n")


if __name__ == "__main__":
    with open(os.path.join(HERE, "country-road.xodr"), "w") as f:
        f.write(country())
    os.makedirs(os.path.join(HERE, "..", "tests", "data", "road"), exist_ok=True)
    with open(os.path.join(HERE, "..", "tests", "data", "road", "pair-course.xodr"), "w") as f:
        f.write(pair())
    with open(os.path.join(HERE, "..", "tests", "data", "road", "route.xodr"), "w") as f:
        f.write(route())
