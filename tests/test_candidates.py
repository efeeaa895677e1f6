"""Candidate (frame, LU) pairs: FrameNet first, then in-domain LUs, then WordNet back-off."""

from frameplan.nlp.candidates import CandidateIndex, frames_of, wordnet_backoff


def test_framenet_lemmas_use_their_own_lus(lexicon):
    index = CandidateIndex(lexicon, {}, {})
    cands = index.candidates("take", "v")
    assert {"Taking", "Removing", "Bringing"} <= set(frames_of(cands))
    assert all(c.relation == "lex" and c.lu == "take.v" for c in cands)


def test_in_domain_units_grow_the_candidate_set(lexicon):
    index = CandidateIndex(lexicon, {"pick up.v": ["Taking"], "take.v": ["Taking"]}, {})
    assert [(c.frame, c.relation) for c in index.candidates("pick up", "v")] == [
        ("Becoming_aware", "lex"), ("Taking", "dom")]
    marked = {c.frame: c.relation for c in index.candidates("take", "v")}
    assert marked["Taking"] == "lex+dom" and marked["Removing"] == "lex"


def test_unknown_lemma_backs_off_to_wordnet_relatives(lexicon, wordnet):
    table = wordnet_backoff(wordnet, lexicon, lemmas=["wipe", "switch_on", "fetch"])
    assert "wipe.v" in table and not lexicon.units("wipe", "v")
    index = CandidateIndex(lexicon, {}, table)
    wipe = index.candidates("wipe", "v")
    assert wipe and {c.relation for c in wipe} <= {"syn", "hyper"}
    assert all(c.lu != "wipe.v" for c in wipe)  # the LUs are the relatives'
    switch_on = index.candidates("switch on", "v")
    assert ("Change_operational_state", "turn on.v", "syn") in {
        (c.frame, c.lu, c.relation) for c in switch_on}
    assert index.candidates("hand across", "v") == tuple(
        c for c in index.candidates("hand across", "v") if c.relation == "base")
    assert "Giving" in frames_of(index.candidates("hand across", "v"))


def test_a_word_nobody_knows_has_no_candidates(lexicon):
    assert CandidateIndex(lexicon, {}, {}).candidates("frobnicate", "v") == ()
