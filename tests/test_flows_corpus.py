"""The flows corpus is well-formed, as its README's Validation section says."""

from frameplan.eval.flows import read_flows
from frameplan.knowledge.annotations import locate_text
from frameplan.knowledge.lexicon import load_lexicon
from frameplan.knowledge.taxonomy import load_taxonomy


def _problems(record, lexicon, taxonomy) -> list[str]:
    texts = record["flow"] if "flow" in record else [record["text"]]
    out = []

    def at(item, ref):
        try:
            return locate_text(texts[item], ref)
        except (ValueError, IndexError):
            out.append(f"span {ref!r}")
            return None

    for f in record["frames"]:
        k = f.get("item", 0)
        names = {e.name for e in lexicon.frame(f["frame"]).elements}
        target = at(k, f["target"])
        for name, span in f["elements"].items():
            out += [f"{f['frame']} has no {name}"] if name not in names else []
            at(k, span)
        for name, where in (f.get("recovered") or {}).items():
            j = where.get("item", 0)
            span = at(j, where["span"])
            earlier = j < k if "flow" in record else not (span and target) or span[0] < target[0]
            if not earlier:
                out.append(f"recovered {name} is not earlier")
        for name, where in (f.get("refers") or {}).items():
            j = where.get("item", k)
            span, pronoun = at(j, where["span"]), at(k, f["elements"].get(name, "\0"))
            if span and pronoun and (j, span[0]) >= (k, pronoun[0]):
                out.append(f"antecedent of {name} is not earlier")
        for group in taxonomy.recoverable(f["frame"]):
            said = sum((g in f["elements"]) + (g in (f.get("recovered") or {}))
                       + (g in (f.get("unspecified") or ())) for g in group)
            if said != 1:
                out.append(f"{f['frame']} {'|'.join(group)} stated {said} times")
    return out


def test_every_flow_record_is_well_formed():
    lexicon, _ = load_lexicon()
    taxonomy = load_taxonomy()
    records = list(read_flows())
    ids = [r["id"] for r in records]
    assert len(ids) == len(set(ids))
    assert {r["split"] for r in records} == {"dev", "test"}
    assert {r["type"] for r in records} <= {"task", "desire"}
    bad = {r["id"]: p for r in records if (p := _problems(r, lexicon, taxonomy))}
    assert not bad, sorted(bad)  # only the ids: the test split is not to be read
    assert sum(r["split"] == "dev" for r in records) >= 200
