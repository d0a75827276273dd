import random, shutil, pathlib, sys
out = pathlib.Path('/work/main/tests/data/icons'); 
if out.exists(): shutil.rmtree(out)
rng = random.Random(2026)
M='mdi-svg-7.4.47/package/svg'; F='fortawesome-fontawesome-free-7.3.1/package/svgs'; G='material-design-icons-3.0.1/package'; A='adwaita/usr/share/icons/Adwaita/scalable'
fam = {
 'mdi': sorted(pathlib.Path(M).glob('*.svg')),
 'fontawesome': sorted(pathlib.Path(F).glob('solid/*.svg'))+sorted(pathlib.Path(F).glob('regular/*.svg')),
 'material': sorted(pathlib.Path(G).glob('*/svg/production/ic_*_24px.svg')),
 'adwaita': sorted(pathlib.Path(A).glob('*/*-symbolic.svg')),
}
named = {
 'mdi': 'weather-night white-balance-sunny play pause bell bell-off heart heart-outline battery-20 battery-80 cog volume-high music-note emoticon-sad folder home arrow-right arrow-left'.split(),
 'fontawesome': 'solid/poop solid/bell solid/bell-slash solid/house solid/heart solid/moon solid/sun solid/play solid/pause solid/gear solid/volume-high solid/music solid/face-sad-tear solid/folder solid/arrow-right solid/arrow-left regular/heart regular/bell regular/moon regular/sun regular/folder'.split(),
 'material': [],
 'adwaita': 'actions/edit-undo-symbolic actions/edit-redo-symbolic status/battery-level-20-symbolic status/battery-level-80-symbolic'.split(),
}
for f, files in fam.items():
    d = out / f; d.mkdir(parents=True)
    chosen = set(rng.sample(files, 80))
    for n in named[f]:
        chosen |= {p for p in files if str(p).endswith('/' + n + '.svg')}
    for p in sorted(chosen):
        name = p.name if f in ('mdi','material') else p.parent.name + '-' + p.name
        shutil.copy(p, d / name)
    print(f, len(chosen))
