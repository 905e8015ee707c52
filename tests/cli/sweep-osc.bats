#!/usr/bin/env bats
# vdtest sweep with its grid from an OpenSCENARIO ParameterValueDistribution
# (.xosc): the same table as the native sweep file with the same grid, the
# same stochastic points on every run, -j and shard, the points recomputed
# by an independent implementation of the generator (Python), and every bad
# input an error at FILE:LINE:COL with exit 2 and nothing written.
bats_require_minimum_version 1.5.0
load common

setup_file() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    export SRC
}

setup() {
    cd "$BATS_TEST_TMPDIR"
}

# xosc FILE BODY: an OpenSCENARIO 1.2 distribution file around BODY (the
# content of ParameterValueDistribution), 4 lines before BODY
xosc() {
    cat >"$1" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<OpenSCENARIO>
  <FileHeader revMajor="1" revMinor="2" date="2026-12-18T00:00:00" description="test" author="vdtest"/>
  <ParameterValueDistribution>
$2
  </ParameterValueDistribution>
</OpenSCENARIO>
EOF
}

# osc_sweep FILE XOSC MAP [SCENARIO]: a sweep file taking its grid from XOSC
osc_sweep() {
    cat >"$1" <<EOF
name: osc
scenario: ${4:-$SRC/scenarios/step-steer-80.yaml}
openscenario:
  file: $2
  map: $3
EOF
}

# bad_input SWEEP WHERE TEXT: exit 2, the first error line starts with
# WHERE (FILE:LINE:COL: ) and holds TEXT, no output directory
bad_input() {
    run --separate-stderr "$VDTEST" sweep "$1" -o out
    [ "$status" -eq 2 ]
    printf '%s\n' "$stderr" | grep -F -- "$2" | grep -qF -- "$3"
    [ ! -e out ]
}

@test "the shipped .xosc deterministic distribution and the native sweep file give byte-identical results.csv" {
    run --separate-stderr "$VDTEST" sweep "$SRC/scenarios/sweeps/cg-height-slalom-osc.yaml" -o osc -j 2
    [ "$status" -eq 0 ]
    "$VDTEST" sweep "$SRC/scenarios/sweeps/cg-height-slalom.yaml" -o native -j 2 2>/dev/null
    cmp osc/results.csv native/results.csv
    # 41 points, 0.55 .. 0.95 m, and the table really varies (rollover at the top)
    [ "$(wc -l <osc/results.csv)" -eq 42 ]
    [ "$(sed -n 2p osc/results.csv | cut -d, -f2)" = "0.55" ]
    [ "$(sed -n 42p osc/results.csv | cut -d, -f2)" = "0.95" ]
    grep -q ',fail,"rollover' osc/results.csv
    # the FileHeader and ScenarioFile are reported once, as a note
    [ "$(printf '%s\n' "$stderr" | grep -c 'note: .*cg-height-slalom.xosc: the FileHeader')" -eq 1 ]
}

@test "a ValueSetDistribution and a single-parameter distribution: their product, the same table as the native grid + zip" {
    xosc d.xosc '    <Deterministic>
      <DeterministicMultiParameterDistribution>
        <ValueSetDistribution>
          <ParameterValueSet>
            <ParameterAssignment parameterRef="Mass" value="1500"/>
            <ParameterAssignment parameterRef="Yaw" value="2400"/>
          </ParameterValueSet>
          <ParameterValueSet>
            <ParameterAssignment parameterRef="Yaw" value="2700"/>
            <ParameterAssignment parameterRef="Mass" value="1700 kg"/>
          </ParameterValueSet>
        </ValueSetDistribution>
      </DeterministicMultiParameterDistribution>
      <DeterministicSingleParameterDistribution parameterName="Speed">
        <DistributionSet>
          <Element value="60 km/h"/>
          <Element value="80 km/h"/>
        </DistributionSet>
      </DeterministicSingleParameterDistribution>
    </Deterministic>'
    osc_sweep o.yaml d.xosc '{Mass: vehicle.mass, Yaw: vehicle.inertia.yaw, Speed: maneuver.initial_speed}'
    cat >n.yaml <<EOF
name: native
scenario: $SRC/scenarios/step-steer-80.yaml
zip:
  - {vehicle.mass: [1500, 1700 kg], vehicle.inertia.yaw: [2400, 2700]}
grid:
  maneuver.initial_speed: [60 km/h, 80 km/h]
EOF
    "$VDTEST" sweep o.yaml -o o -j 2 2>/dev/null
    "$VDTEST" sweep n.yaml -o n -j 2 2>/dev/null
    # the columns come in the .xosc's order (Mass, Yaw, Speed): the native
    # file above lists the zip group first so that they agree
    cmp o/results.csv n/results.csv
    # first distribution slowest: (1500, 2400) at 60 then 80 km/h, then (1700 kg, 2700)
    python3 - o/results.csv <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
got = [(r["vehicle.mass"], r["vehicle.inertia.yaw"], r["maneuver.initial_speed"]) for r in rows]
assert got == [("1500", "2400", "60 km/h"), ("1500", "2400", "80 km/h"),
               ("1700 kg", "2700", "60 km/h"), ("1700 kg", "2700", "80 km/h")], got
EOF
}

@test "a stochastic distribution: the same seed gives the same points in two runs, on -j 1 and -j 2, and sharded + merged" {
    f="$SRC/scenarios/sweeps/mass-cg-stochastic.yaml"
    # the first 5 s of the slalom (the first two cones): enough for every
    # point's KPIs to depend on its mass and CG height, a fifth of the time
    short="--set simulation.duration=5s"
    "$VDTEST" sweep "$f" -o a -j 1 $short 2>/dev/null
    "$VDTEST" sweep "$f" -o b -j 2 $short 2>/dev/null
    cmp a/results.csv b/results.csv
    "$VDTEST" sweep "$f" -o s1 --shard 1/2 -j 1 $short 2>/dev/null
    "$VDTEST" sweep "$f" -o s2 --shard 2/2 -j 2 $short 2>/dev/null
    "$VDTEST" merge s1 s2 -o m 2>/dev/null
    cmp a/results.csv m/results.csv
    # 20 points, all distinct, inside their ranges (mass cut to 1450-1750 kg)
    [ "$(wc -l <a/results.csv)" -eq 21 ]
    python3 - a/results.csv <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 20
m = [float(r["vehicle.mass"]) for r in rows]
h = [float(r["vehicle.cg_height"]) for r in rows]
assert all(1450 <= x <= 1750 for x in m), m
assert all(0.60 <= x < 0.85 for x in h), h
assert len(set(m)) == 20 and len(set(h)) == 20
EOF
    # the points are in manifest.json's identity: the resumed sweep agrees
    "$VDTEST" sweep "$f" -o a --resume $short 2>/dev/null
    cmp a/results.csv b/results.csv
}

@test "stochastic points equal an independent implementation of xoshiro256** / splitmix64 (uniform, weighted set, truncated normal, histogram)" {
    xosc s.xosc '    <Stochastic numberOfTestRuns="6" randomSeed="2026">
      <StochasticDistribution parameterName="Speed">
        <UniformDistribution><Range lowerLimit="15" upperLimit="25"/></UniformDistribution>
      </StochasticDistribution>
      <StochasticDistribution parameterName="Mu">
        <ProbabilityDistributionSet>
          <Element value="dry" weight="3"/>
          <Element value="wet" weight="1"/>
        </ProbabilityDistributionSet>
      </StochasticDistribution>
      <StochasticDistribution parameterName="Mass">
        <NormalDistribution expectedValue="1600" variance="10000">
          <Range lowerLimit="1550" upperLimit="1700"/>
        </NormalDistribution>
      </StochasticDistribution>
      <StochasticDistribution parameterName="Cg">
        <Histogram>
          <HistogramBin weight="1"><Range lowerLimit="0.5" upperLimit="0.55"/></HistogramBin>
          <HistogramBin weight="2"><Range lowerLimit="0.55" upperLimit="0.6"/></HistogramBin>
        </Histogram>
      </StochasticDistribution>
    </Stochastic>'
    osc_sweep o.yaml s.xosc '{Speed: maneuver.initial_speed, Mu: road.mu, Mass: vehicle.mass, Cg: vehicle.cg_height}'
    "$VDTEST" sweep o.yaml -o o -j 2 2>/dev/null
    python3 - o/results.csv <<'EOF'
import csv, math, sys
M = (1 << 64) - 1
def splitmix(state):
    state = (state + 0x9E3779B97F4A7C15) & M
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M
    return state, z ^ (z >> 31)
def rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & M
st, s = 2026, []
for _ in range(4):
    st, z = splitmix(st)
    s.append(z)
def nxt():
    out = (rotl((s[1] * 5) & M, 7) * 9) & M
    t = (s[1] << 17) & M
    s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3]; s[2] ^= t
    s[3] = rotl(s[3], 45)
    return out
def uni():
    return (nxt() >> 11) * 2.0 ** -53
def normal():                           # Marsaglia's polar method, one of the pair
    while True:
        u, v = 2 * uni() - 1, 2 * uni() - 1
        q = u * u + v * v
        if 0 < q < 1:
            return u * math.sqrt(-2 * math.log(q) / q)
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 6
for r in rows:
    speed = 15 + uni() * (25 - 15)       # m/s (SI); per run, the parameters in file order
    mu = "dry" if uni() * 4 < 3 else "wet"
    while True:                          # truncated to its Range by rejection
        mass = 1600 + 100 * normal()
        if 1550 <= mass <= 1700:
            break
    w = uni() * 3
    lo, hi = (0.5, 0.55) if w < 1 else (0.55, 0.6)
    cg = lo + uni() * (hi - lo)
    assert float(r["maneuver.initial_speed"]) == speed, (r["maneuver.initial_speed"], speed)
    assert r["road.mu"] == mu, (r["road.mu"], mu)
    # Python's log is libm's, vdtest's its own: within 2 ulp of each other,
    # so the masses agree to 1e-13 relative (the uniforms exactly)
    assert abs(float(r["vehicle.mass"]) - mass) <= 1e-13 * mass, (r["vehicle.mass"], mass)
    assert float(r["vehicle.cg_height"]) == cg, (r["vehicle.cg_height"], cg)
print("ok")
EOF
}

@test "bad .xosc: no distribution (a ParameterValueDistribution without one, a file without a ParameterValueDistribution)" {
    osc_sweep o.yaml d.xosc '{H: vehicle.cg_height}'
    xosc d.xosc '    <ScenarioFile filepath="x.xosc"/>'
    bad_input o.yaml "d.xosc:4:3: " "holds no distribution"
    printf '<?xml version="1.0"?>\n<OpenSCENARIO>\n  <FileHeader revMajor="1" revMinor="2"/>\n</OpenSCENARIO>\n' >d.xosc
    bad_input o.yaml "d.xosc:2:1: " "holds no <ParameterValueDistribution>: no distribution"
}

@test "bad .xosc: an unknown element where a distribution is expected" {
    osc_sweep o.yaml d.xosc '{H: vehicle.cg_height}'
    xosc d.xosc '    <Deterministic>
      <DeterministicSingleParameterDistribution parameterName="H">
        <DistributionRnage stepWidth="0.1"><Range lowerLimit="0.5" upperLimit="0.7"/></DistributionRnage>
      </DeterministicSingleParameterDistribution>
    </Deterministic>'
    bad_input o.yaml "d.xosc:7:9: " "unknown element <DistributionRnage> in <DeterministicSingleParameterDistribution> (did you mean <DistributionRange>?)"
}

@test "bad .xosc: a non-numeric value" {
    osc_sweep o.yaml d.xosc '{H: vehicle.cg_height}'
    xosc d.xosc '    <Deterministic>
      <DeterministicSingleParameterDistribution parameterName="H">
        <DistributionRange stepWidth="0.1"><Range lowerLimit="0.5" upperLimit="seven"/></DistributionRange>
      </DeterministicSingleParameterDistribution>
    </Deterministic>'
    bad_input o.yaml "d.xosc:7:68: " 'upperLimit="seven": expected a number'
}

@test "bad .xosc: stepWidth <= 0" {
    osc_sweep o.yaml d.xosc '{H: vehicle.cg_height}'
    xosc d.xosc '    <Deterministic>
      <DeterministicSingleParameterDistribution parameterName="H">
        <DistributionRange stepWidth="0"><Range lowerLimit="0.5" upperLimit="0.7"/></DistributionRange>
      </DeterministicSingleParameterDistribution>
    </Deterministic>'
    bad_input o.yaml "d.xosc:7:28: " "stepWidth=0: must be > 0"
    sed -i 's/stepWidth="0"/stepWidth="-0.1"/' d.xosc
    bad_input o.yaml "d.xosc:7:28: " "stepWidth=-0.1: must be > 0"
}

@test "bad .xosc: a variance < 0" {
    osc_sweep o.yaml d.xosc '{H: vehicle.cg_height}'
    xosc d.xosc '    <Stochastic numberOfTestRuns="4" randomSeed="1">
      <StochasticDistribution parameterName="H">
        <NormalDistribution expectedValue="0.6" variance="-0.01"/>
      </StochasticDistribution>
    </Stochastic>'
    bad_input o.yaml "d.xosc:7:49: " "variance=-0.01: must be >= 0"
}

@test "bad .xosc: numberOfTestRuns missing" {
    osc_sweep o.yaml d.xosc '{H: vehicle.cg_height}'
    xosc d.xosc '    <Stochastic randomSeed="1">
      <StochasticDistribution parameterName="H">
        <UniformDistribution><Range lowerLimit="0.5" upperLimit="0.7"/></UniformDistribution>
      </StochasticDistribution>
    </Stochastic>'
    bad_input o.yaml "d.xosc:5:5: " "<Stochastic>: missing attribute 'numberOfTestRuns'"
}

@test "bad .xosc: not well-formed XML (truncated): libxml2's message at its line" {
    osc_sweep o.yaml d.xosc '{H: vehicle.cg_height}'
    printf '<OpenSCENARIO>\n  <FileHeader revMajor="1" revMinor="2">\n' >d.xosc
    bad_input o.yaml "d.xosc:3:" "not well-formed XML"
}

@test "the map: an unmapped parameter is an error at its element in the .xosc, a map entry naming no parameter at its line" {
    xosc d.xosc '    <Deterministic>
      <DeterministicSingleParameterDistribution parameterName="CgHeight">
        <DistributionSet><Element value="0.6"/></DistributionSet>
      </DeterministicSingleParameterDistribution>
      <DeterministicSingleParameterDistribution parameterName="Mass">
        <DistributionSet><Element value="1500"/></DistributionSet>
      </DeterministicSingleParameterDistribution>
    </Deterministic>'
    osc_sweep o.yaml d.xosc '{CgHeight: vehicle.cg_height}'
    bad_input o.yaml "d.xosc:9:49: " "parameter 'Mass' is not mapped to a --set path"
    osc_sweep o.yaml d.xosc '{CgHeight: vehicle.cg_height, Mass: vehicle.mass, Speed: maneuver.initial_speed}'
    bad_input o.yaml "o.yaml:5:58: " "'Speed' names no parameter of d.xosc (it distributes CgHeight, Mass)"
    # a path that is no key, and a value the loader refuses: at their lines
    osc_sweep o.yaml d.xosc '{CgHeight: vehicle.cg_heigth, Mass: vehicle.mass}'
    bad_input o.yaml "o.yaml:5:19: " "did you mean 'cg_height'"
    sed -i 's/value="1500"/value="-1500"/' d.xosc
    osc_sweep o.yaml d.xosc '{CgHeight: vehicle.cg_height, Mass: vehicle.mass}'
    bad_input o.yaml "d.xosc:10:35: " "vehicle.mass=-1500 (the value of the axis): vehicle.mass: must be > 0"
    # the sweep file's keys are strict too
    printf 'name: x\nscenario: %s\nopenscenario: {file: d.xosc, mapp: {}}\n' "$SRC/scenarios/step-steer-80.yaml" >k.yaml
    bad_input k.yaml "k.yaml:3:30: " "unknown key 'mapp' in openscenario (did you mean 'map'?)"
    printf 'name: x\nscenario: %s\nopenscenario: {file: none.xosc, map: {A: b.c}}\n' "$SRC/scenarios/step-steer-80.yaml" >k.yaml
    bad_input k.yaml "k.yaml:3:22: " "openscenario.file: cannot open"
}

@test "a ScenarioFile other than the sweep's base scenario is a note, not dropped silently; the base scenario is the sweep file's" {
    xosc d.xosc '    <ScenarioFile filepath="scenarios/other.xosc"/>
    <Deterministic>
      <DeterministicSingleParameterDistribution parameterName="M">
        <DistributionSet><Element value="1500"/><Element value="1600"/></DistributionSet>
      </DeterministicSingleParameterDistribution>
    </Deterministic>'
    osc_sweep o.yaml d.xosc '{M: vehicle.mass}'
    run --separate-stderr "$VDTEST" sweep o.yaml -o o
    [ "$status" -eq 0 ]
    [ "$(printf '%s\n' "$stderr" | grep -c 'note:')" -eq 1 ]
    printf '%s\n' "$stderr" | grep -q "its ScenarioFile (line 5) names .*scenarios/other.xosc instead"
    printf '%s\n' "$stderr" | grep -q "the base scenario is the sweep file's (.*step-steer-80.yaml)"
    [ "$(cut -d, -f2 o/results.csv | paste -sd' ')" = "vehicle.mass 1500 1600" ]
}
