#!/usr/bin/env bats
# OpenDRIVE roads: the same course as YAML and as .xodr gives byte-identical
# traces; the shipped country road runs; vdtest road's table (shape, exact
# stations, a YAML road) and picture; the bad inputs of the issue (a
# truncated file, a road id that does not exist, a lane missing at some
# station, a spiral of zero length) each at FILE:LINE:COL, exit 2, nothing
# written; what the file holds and vdtest does not use: one note.
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    cd "$BATS_TEST_TMPDIR"
    mkdir -p tests/data/road roads scenarios
    cp -r "$SRC/vehicles" .
    cp "$SRC"/tests/data/road/* tests/data/road/
    cp "$SRC"/roads/*.xodr roads/
    cp "$SRC"/scenarios/country-road-80.yaml scenarios/
}

# bad XODR: a scenario on roads/bad.xodr (road 10, lane -1)
bad_scenario() {
    sed -e 's|../roads/country-road.xodr|../roads/bad.xodr|' scenarios/country-road-80.yaml \
        >scenarios/bad.yaml
}

@test "the same course as YAML and as OpenDRIVE: byte-identical traces" {
    run --separate-stderr "$VDTEST" run tests/data/road/pair-yaml.yaml -o yaml
    [ "$status" -eq 0 ]
    run --separate-stderr "$VDTEST" run tests/data/road/pair-xodr.yaml -o xodr
    [ "$status" -eq 0 ]
    cmp yaml/trace.csv xodr/trace.csv
    # the course is driven through its curves, not just along a line
    [ "$(wc -l <xodr/trace.csv)" -gt 1000 ]
    awk -F, 'NR > 2 && ($13 > 0.1 || $13 < -0.1) { n++ } END { exit !(n > 100) }' xodr/trace.csv
}

@test "lanes given by their borders (OpenDRIVE <border>) are the lanes the same widths give" {
    # the pair course's lane -1: laneOffset 3.5 m and a 7 m width, i.e. its
    # outer border at t = 3.5 - 7 = -3.5 m from the reference line
    sed -e 's|<width sOffset="0" a="7" b="0" c="0" d="0"/>|<border sOffset="0" a="-3.5" b="0" c="0" d="0"/>|' \
        tests/data/road/pair-course.xodr >tests/data/road/pair-border.xodr
    ! cmp -s tests/data/road/pair-course.xodr tests/data/road/pair-border.xodr
    sed -e 's|pair-course.xodr|pair-border.xodr|' tests/data/road/pair-xodr.yaml >tests/data/road/pair-border.yaml
    run --separate-stderr "$VDTEST" run tests/data/road/pair-xodr.yaml -o w
    [ "$status" -eq 0 ]
    run --separate-stderr "$VDTEST" run tests/data/road/pair-border.yaml -o b
    [ "$status" -eq 0 ]
    ! grep -q 'note:' <<<"$stderr" # the border records are used, not ignored
    cmp w/trace.csv b/trace.csv
    # a widening lane -2 outside it: by width records (3 m + 0.01 m per m)
    # and by its border (-3.5 - 3 - 0.01 ds), and a border given beside
    # widths (the widths win, the border is reported unused)
    lanes() {
        python3 -c 'import sys; s = open(sys.argv[2]).read(); print(s.replace("</right>", sys.argv[1] + "\n        </right>"))' \
            "$1" tests/data/road/pair-course.xodr
    }
    lanes '<lane id="-2" type="driving" level="false"><width sOffset="0" a="3" b="0.01" c="0" d="0"/></lane>' >tests/data/road/w2.xodr
    lanes '<lane id="-2" type="driving" level="false"><border sOffset="0" a="-6.5" b="-0.01" c="0" d="0"/></lane>' >tests/data/road/b2.xodr
    lanes '<lane id="-2" type="driving" level="false"><width sOffset="0" a="3" b="0.01" c="0" d="0"/><border sOffset="0" a="-99" b="0" c="0" d="0"/></lane>' >tests/data/road/wb2.xodr
    for f in w2 b2 wb2; do
        run --separate-stderr "$VDTEST" road tests/data/road/$f.xodr --lane -2 --step 10 -o $f.csv
        [ "$status" -eq 0 ] || { echo "$f: $stderr"; return 1; }
        [ "$f" != wb2 ] || [[ "$stderr" == *"border"* ]] || { echo "wb2: no note: $stderr"; return 1; }
    done
    cmp w2.csv wb2.csv
    # border and widths: the same lane centre to 1e-12 m (the width is the
    # difference of two borders there, the sum of widths here: the last
    # bits differ), and on the first straight the width 3 + 0.01 s_ref,
    # where the lane's centre runs at a slope of half the widening, 0.005,
    # so its station s is s_ref sqrt(1 + 0.005^2)
    python3 - w2.csv b2.csv <<'PY'
import csv, sys
w = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
assert len(w) == len(b) > 30, (len(w), len(b))
for rw, rb in zip(w, b):
    for k in rw:
        assert abs(float(rw[k]) - float(rb[k])) <= 1e-12, (k, rw, rb)
    s = float(rw["s"])
    if s <= 100:
        assert abs(float(rw["width"]) - (3 + 0.01 * s / (1 + 0.005**2) ** 0.5)) <= 1e-9, rw
PY
}

@test "the country road: lane -1 at 80 km/h; what a file holds and vdtest does not use: one note" {
    run --separate-stderr "$VDTEST" run scenarios/country-road-80.yaml -o out
    [ "$status" -eq 0 ]
    ! grep -q 'note:' <<<"$stderr" # the shipped road holds only what vdtest uses
    # on the lane's centre: it starts 1.625 m right of the reference line
    zcat out/trace.csv.gz | awk -F, 'NR == 3 { exit !($5 == -1.625) }'
    # up the hill: the trace's station passes 880 m
    zcat out/trace.csv.gz | tail -1 | awk -F, '{ exit !($2 > 880) }'
    # signals, objects, road marks, a type record, a junction: named once
    sed -e 's|</planView>|</planView><type s="0" type="rural"/>|' \
        -e 's|</lanes>|</lanes><objects><object id="1" s="1" t="0"/></objects><signals><signal id="1" s="1" t="0"/><signal id="2" s="2" t="0"/></signals>|' \
        -e 's|<material sOffset="0" friction="0.95" surface="asphalt"/>|&<roadMark sOffset="0" type="solid"/>|' \
        -e 's|</OpenDRIVE>|<junction id="5"/></OpenDRIVE>|' roads/country-road.xodr >roads/more.xodr
    sed -e 's|../roads/country-road.xodr|../roads/more.xodr|' scenarios/country-road-80.yaml >scenarios/more.yaml
    run --separate-stderr "$VDTEST" run scenarios/more.yaml -o out2
    [ "$status" -eq 0 ]
    [ "$(grep -c 'note:' <<<"$stderr")" -eq 1 ]
    grep -q '^vdtest: note: roads/more.xodr: ignored (vdtest does not use them): 1 <type>, 1 <objects>, 1 <signals>, 4 <roadMark>, 1 <junction>$' <<<"$stderr"
    cmp <(zcat out/trace.csv.gz) <(zcat out2/trace.csv.gz) # and nothing else changes
}

@test "vdtest road: the header, the reference line's stations, the end" {
    run --separate-stderr "$VDTEST" road roads/country-road.xodr --step 100
    [ "$status" -eq 0 ]
    [ "${lines[0]}" = "s,x,y,z,hdg,curvature,superelevation,width" ]
    [ "${#lines[@]}" -eq 12 ] # the header, 0, 100, ..., 900 and the end 920
    [ "${lines[11]%%,*}" = "920" ]
    # at s = 150 the first spiral starts at (150, 0), heading 0
    run --separate-stderr "$VDTEST" road roads/country-road.xodr --at 150,300
    [ "$(cut -d, -f1-3,5-8 <<<"${lines[1]}")" = "150,150,0,0,0,0,6.5" ]
    # in the arc: curvature 1/200, superelevation -0.04 rad
    [ "$(cut -d, -f6,7 <<<"${lines[2]}")" = "0.0050000000000000001,-0.040000000000000001" ]
}

@test "vdtest road: a lane's centre, a YAML scenario's road, -o and --plot" {
    run --separate-stderr "$VDTEST" road roads/country-road.xodr --lane -1 --at 0 -o lane.csv
    [ "$status" -eq 0 ]
    [ "$(sed -n 2p lane.csv)" = "0,0,-1.625,0,0,0,0,3.25" ]
    run --separate-stderr "$VDTEST" road tests/data/road/pair-yaml.yaml --at 0,100
    [ "$status" -eq 0 ]
    [ "${lines[2]}" = "100,100,0,0,0,0,0,7" ]
    if ! command -v gnuplot >/dev/null; then
        skip "no gnuplot on this machine"
    fi
    run --separate-stderr "$VDTEST" road roads/country-road.xodr --lane -1 --plot road.png -o /dev/null
    [ "$status" -eq 0 ]
    [ "$(head -c 8 road.png | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ]
}

@test "vdtest road: bad options exit 2 with a message" {
    run --separate-stderr "$VDTEST" road roads/country-road.xodr --step 0
    [ "$status" -eq 2 ]
    grep -q -- "--step '0': must be > 0" <<<"$stderr"
    run --separate-stderr "$VDTEST" road roads/country-road.xodr --step 1 --at 5
    [ "$status" -eq 2 ]
    run --separate-stderr "$VDTEST" road roads/country-road.xodr --at 1,x
    [ "$status" -eq 2 ]
    run --separate-stderr "$VDTEST" road roads/country-road.xodr --lane left
    [ "$status" -eq 2 ]
    run --separate-stderr "$VDTEST" road tests/data/road/pair-yaml.yaml --lane -1
    [ "$status" -eq 2 ]
    run --separate-stderr "$VDTEST" road
    [ "$status" -eq 2 ]
    run --separate-stderr "$VDTEST" road roads/country-road.xodr --road 99 -o t.csv
    [ "$status" -eq 2 ]
    grep -q "has no road '99' (its roads: '10')" <<<"$stderr"
    [ ! -e t.csv ]
}

@test "a truncated .xodr: libxml2's FILE:LINE:COL, exit 2, nothing written" {
    head -c 3000 roads/country-road.xodr >roads/bad.xodr
    bad_scenario
    run --separate-stderr "$VDTEST" run scenarios/bad.yaml -o out
    [ "$status" -eq 2 ]
    grep -Eq '^roads/bad.xodr:[0-9]+:[0-9]+: ' <<<"$stderr"
    [ ! -e out ]
}

@test "a road id that does not exist: at the scenario's road.road" {
    run --separate-stderr "$VDTEST" run scenarios/country-road-80.yaml --set road.road=7 -o out
    [ "$status" -eq 2 ]
    grep -q "road.road: .*has no road '7' (its roads: '10')" <<<"$stderr"
    [ ! -e out ]
}

@test "a lane that does not exist at some station: at its laneSection's line" {
    # lane -2 exists only in the first section: drop it from the second
    awk '/<laneSection s="500">/ { sec = 1 } sec && /<lane id="-2"/ { skip = 1 }
         skip { if (/<\/lane>/) skip = 0; next } { print }' roads/country-road.xodr >roads/bad.xodr
    bad_scenario
    run --separate-stderr "$VDTEST" run scenarios/bad.yaml --set road.lane=-2 -o out
    [ "$status" -eq 2 ]
    line=$(grep -n '<laneSection s="500">' roads/bad.xodr | cut -d: -f1)
    grep -q "^roads/bad.xodr:$line:1: road '10': lane -2 does not exist in the laneSection at s = 500 m" <<<"$stderr"
    [ ! -e out ]
    # and one that exists nowhere: at the first section
    run --separate-stderr "$VDTEST" run scenarios/country-road-80.yaml --set road.lane=-5 -o out
    [ "$status" -eq 2 ]
    grep -q "lane -5 does not exist in the laneSection at s = 0 m" <<<"$stderr"
}

@test "a spiral with zero length: at its line" {
    sed -e '0,/length="60"><spiral/s//length="0"><spiral/' roads/country-road.xodr >roads/bad.xodr
    bad_scenario
    run --separate-stderr "$VDTEST" run scenarios/bad.yaml -o out
    [ "$status" -eq 2 ]
    line=$(grep -n 'length="0"><spiral' roads/bad.xodr | cut -d: -f1)
    grep -q "^roads/bad.xodr:$line:1: <spiral>: the record's length must be > 0" <<<"$stderr"
    [ ! -e out ]
}

@test "unsupported geometry, a bad number, a record off its predecessor's end, opendrive with centerline" {
    sed -e 's|<line/></geometry>|<clothoid/></geometry>|' roads/country-road.xodr >roads/bad.xodr
    bad_scenario
    run --separate-stderr "$VDTEST" run scenarios/bad.yaml -o out
    [ "$status" -eq 2 ]
    grep -q "unsupported geometry <clothoid>" <<<"$stderr"
    sed -e 's|hdg="0.75"|hdg="0.75x"|' roads/country-road.xodr >roads/bad.xodr
    run --separate-stderr "$VDTEST" run scenarios/bad.yaml -o out
    [ "$status" -eq 2 ]
    grep -q "attribute 'hdg' is not a finite number" <<<"$stderr"
    # 0.01 mm off: a note, the road is chained; 1 m off: an error
    sed -e 's|x="316.30526606195258"|x="316.30527606195258"|' roads/country-road.xodr >roads/bad.xodr
    run --separate-stderr "$VDTEST" run scenarios/bad.yaml -o out
    [ "$status" -eq 0 ]
    # (the record moved, and the next one from the moved one's end)
    grep -q "note: .*road '10': 2 geometry records start off the previous record's end" <<<"$stderr"
    sed -e 's|x="316.30526606195258"|x="317.30526606195258"|' roads/country-road.xodr >roads/bad.xodr
    run --separate-stderr "$VDTEST" run scenarios/bad.yaml -o out2
    [ "$status" -eq 2 ]
    grep -q "starts 1 m from the previous record's end" <<<"$stderr"
    run --separate-stderr "$VDTEST" run scenarios/country-road-80.yaml --set road.half_width=3 -o out3
    [ "$status" -eq 2 ]
    grep -q "road.half_width cannot go with it" <<<"$stderr"
}

@test "a route through a junction: road 1, the connecting road 2, road 3 against its s" {
    run --separate-stderr "$VDTEST" run tests/data/road/route.yaml -o out
    [ "$status" -eq 0 ]
    # 200 m of the 230.9 m route (18 s at 40 km/h), on the lane (|r| small),
    # well into road 3 (it starts at X = 100 + 100 sin 0.5 = 147.9 m)
    tail -1 out/trace.csv | awk -F, '{ exit !($2 > 195 && $3 < 0.1 && $3 > -0.1 && $4 > 190) }'
    run --separate-stderr "$VDTEST" run tests/data/road/route.yaml --set 'road.route=["1", "3"]' -o out2
    [ "$status" -eq 2 ]
    grep -q "route.xodr:7:1: route: road '1' does not lead to road '3' at its end" <<<"$stderr"
    run --separate-stderr "$VDTEST" run tests/data/road/route.yaml --set 'road.route=["1", "9"]' -o out2
    [ "$status" -eq 2 ]
    grep -q "road.route: .*has no road '9' (route)" <<<"$stderr"
}
