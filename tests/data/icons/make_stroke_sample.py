"""Copy the fixed sample of the stroke icon families (seed 2026, 15 icons each plus the
icons the strokes work names) from the unpacked packages in /work/icons."""
import pathlib
import random
import shutil

ICONS = pathlib.Path('/work/icons')
out = pathlib.Path(__file__).resolve().parent
fam = {
    'lucide': (ICONS / 'lucide-static-1.87.0/package', sorted((ICONS / 'lucide-static-1.87.0/package/icons').glob('*.svg')),
               'house heart'.split()),
    'tabler': (ICONS / 'tabler-icons-3.56.0/package', sorted((ICONS / 'tabler-icons-3.56.0/package/icons/outline').glob('*.svg')),
               'bell bolt'.split()),
    'ionicons': (ICONS / 'ion/package', sorted((ICONS / 'ion/package/dist/svg').glob('*-outline.svg')),
                 'add-circle-outline'.split()),
}
rng = random.Random(2026)
for f, (package, files, named) in fam.items():
    d = out / f
    if d.exists():
        shutil.rmtree(d)
    d.mkdir()
    chosen = set(rng.sample(files, 15)) | {p for p in files if p.stem in named}
    if f == 'ionicons':  # the filled dollar sign of the issue, morphed into add-circle-outline
        chosen.add(package / 'dist/svg/logo-usd.svg')
    for p in sorted(chosen):
        shutil.copy(p, d / p.name)
    shutil.copy(package / 'LICENSE', d / 'LICENSE')
    print(f, len(chosen))
