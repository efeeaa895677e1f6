"""Semantic matching and recovering on real parses: roles, pronouns, recovery, robustness."""

import json

import pytest

from frameplan import api
from frameplan.cli import main
from frameplan.eval.flows import evaluate_flows, read_flows
from frameplan.knowledge.taxonomy import load_taxonomy
from frameplan.nlp.role_rules import RoleRules, read_rules


def roles(frame):
    return {e.name: e.text for e in frame.elements}


def test_taxonomy_chooses_household_senses():
    tax = load_taxonomy()
    assert tax.sense("coke").synset == "coca_cola.n.01"
    assert "Drink" in tax.classes_of("coke")
    assert "Supportable_Obj" in tax.classes_of("table")
    assert "Containable_Obj" in tax.classes_of("fridge")
    assert "Door" in tax.classes_of("fridge door")
    assert "Containable_Obj" not in tax.classes_of("fridge door")
    assert tax.allowed("Taking", "Source") == ("Supportable_Obj", "Containable_Obj", "Room",
                                              "Person")


def test_multiword_prepositions_and_datives(parser):
    f = parser.parse("take food out of the refrigerator").frames[0]
    assert roles(f)["Source"] == "out of the refrigerator"
    f = parser.parse("put the vase in front of the TV").frames[0]
    assert f.frame == "Placing" and roles(f)["Goal"] == "in front of the TV"
    assert f.role("Goal").head == (29, 31)  # "TV"
    f = parser.parse("bring me the beer").frames[0]
    assert roles(f) == {"Goal": "me", "Theme": "the beer"}


def test_pp_on_the_object_becomes_the_source(parser):
    f = parser.parse("pick up the toys from the floor").frames[0]
    assert f.frame == "Taking"
    assert roles(f) == {"Theme": "the toys", "Source": "from the floor"}


def test_paper_flow_recovers_the_fridge_not_the_door(parser):
    flow = ["go to fridge", "open the fridge door", "take the beer", "close the fridge door"]
    take = parser.parse_flow(flow).frames[2]
    assert take.frame == "Taking"
    source = take.role("Source")
    assert source.text == "fridge" and source.rule == "recovered"
    assert source.recovered_from.item == 1 and source.cls == "Containable_Obj"


def test_multi_clause_command_with_pronoun(parser):
    parsed = parser.parse("go to the kitchen, take the coke and bring it to me")
    assert [c.text for c in parsed.clauses] == ["go to the kitchen", "take the coke",
                                                "bring it to me"]
    bring = parsed.frames[2]
    theme = bring.role("Theme")
    assert theme.rule == "pronoun" and theme.synset == "coca_cola.n.01"
    assert parsed.texts[0][slice(*theme.refers_to.span)] == "the coke"
    assert bring.role("Goal").cls == "Person"
    # a room one went to is no recovered Source (rooms are Sources only when said)
    assert parsed.frames[1].role("Source") is None
    assert "Source" in parsed.frames[1].unspecified


@pytest.mark.parametrize("text", ["bring me the coke\nopen the fridge",
                                  "\nbring me the coke.\r\n\n  open the fridge\n",
                                  "bring me the coke \u2028 open the fridge"])
def test_each_line_is_a_sentence(parser, text):
    parsed = parser.parse(text)
    assert [c.text for c in parsed.clauses] == ["bring me the coke", "open the fridge"]
    bring, close = parsed.frames
    assert bring.role("Theme").text == "the coke" and close.role("Agent") is None
    assert close.role("Containing_object").text == "the fridge"
    assert parsed.texts == ("bring me the coke. open the fridge",)
    assert parser.parse_many([text])[0] == parsed


def test_desires_and_politeness(parser):
    assert parser.parse("I have a headache").kind == "desire"
    assert parser.parse("I want you to open the door").kind == "task"
    parsed = parser.parse("Could you please put the cup on the table?")
    assert parsed.kind == "task"
    assert parsed.clauses[0].text == "put the cup on the table"
    assert "Agent" not in roles(parsed.frames[0])


@pytest.mark.parametrize("text", ["!!! ... ???", "Ich möchte ein Bier, bitte.", "x " * 5000])
def test_odd_input_gives_a_result_not_a_crash(parser, text):
    parsed = parser.parse(text)
    assert parsed.kind in ("task", "desire")


def test_empty_and_oversize_requests_are_typed_errors():
    with pytest.raises(api.FrameplanInputError):
        api.parse_parse_request({"id": 1, "text": "   "})
    with pytest.raises(api.FrameplanInputError):
        api.parse_parse_request({"id": 1, "text": "a" * (api.MAX_TEXT_CHARS + 1)})
    with pytest.raises(api.FrameplanInputError):
        api.parse_parse_request({"id": 1, "flow": []})


def test_rule_file_errors_name_the_line(tmp_path):
    bad = tmp_path / "rules.tsv"
    bad.write_text("Placing\tdobj\tTheme\nPlacing\tprep:in\n", encoding="utf-8")
    with pytest.raises(Exception, match=r"rules.tsv:2"):
        read_rules(bad)
    assert RoleRules.load().candidates("Placing", "prep:in", frozenset({"Goal"}))


def test_a_noun_the_tagger_reads_as_an_adjective_is_an_antecedent(parser):
    # spaCy tags "remote" in "find the remote" ADJ (the head of the object): "it" had no
    # antecedent and "find the remote and bring it to me" failed to ground
    parsed = parser.parse("find the remote and bring it to me")
    theme = parsed.frames[1].role("Theme")
    assert theme.rule == "pronoun"
    assert parsed.texts[0][slice(*theme.refers_to.span)] == "the remote"


def test_recovery_and_pronouns_on_the_dev_flows(parser):
    scores = evaluate_flows(parser, read_flows(split="dev"))
    assert scores["recovery"]["n"] >= 30 and scores["recovery"]["accuracy"] >= 85
    assert scores["pronouns"]["n"] >= 70 and scores["pronouns"]["accuracy"] >= 85


def test_cli_parse_writes_jsonl(tmp_path, capsys):
    src = tmp_path / "in.jsonl"
    src.write_text(json.dumps({"id": "a", "flow": ["open the drawer", "take the spoon"]})
                   + "\n" + json.dumps({"id": "b", "text": "I am thirsty"}) + "\n",
                   encoding="utf-8")
    out = tmp_path / "out.jsonl"
    assert main(["parse", str(src), "-o", str(out)]) == 0
    lines = [json.loads(x) for x in out.read_text(encoding="utf-8").splitlines()]
    assert lines[1]["type"] == "desire"
    take = lines[0]["frames"][1]
    source = next(e for e in take["elements"] if e["name"] == "Source")
    assert source["recovered_from"] == {"clause": 0, "item": 0, "span": [5, 15]}
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"id": 1, "text": ""}\n', encoding="utf-8")
    assert main(["parse", str(bad), "-o", str(tmp_path / "never.jsonl")]) == 2
    assert not (tmp_path / "never.jsonl").exists()
    assert "[E302]" in capsys.readouterr().err


def test_particle_objects_small_clauses_and_controlled_subjects(parser):
    f = parser.parse("Look for the honey in the pantry.").frames[0]
    assert f.frame == "Locating"
    assert roles(f) == {"Sought_entity": "the honey", "Ground": "in the pantry"}
    f = parser.parse("Switch on the printer.").frames[0]
    assert roles(f) == {"Device": "the printer"}  # not "on the printer"
    f = parser.parse("Could you make me a hot chocolate?").frames[0]
    assert roles(f) == {"Recipient": "me", "Produced_food": "a hot chocolate"}
    frames = parser.parse("Tell Oliver to switch off his tablet.").frames
    switch = next(x for x in frames if x.frame == "Change_operational_state")
    assert roles(switch)["Agent"] == "Oliver"
    assert roles(switch)["Device"] == "his tablet"


def test_locative_pp_after_the_object_describes_it(parser):
    f = parser.parse("Pick up the trash in the yard.").frames[0]
    assert roles(f) == {"Theme": "the trash in the yard"}
    f = parser.parse("Put the cup in the sink.").frames[0]  # Placing wants its Goal
    assert roles(f) == {"Theme": "the cup", "Goal": "in the sink"}


def test_rules_of_a_lexical_unit_come_first(parser):
    assert roles(parser.parse("Clean up the crayons.").frames[0]) == {"Theme": "the crayons"}
    assert roles(parser.parse("Wash the grapes.").frames[0]) == {"Source": "the grapes"}


def test_a_resolved_pronoun_stands_for_its_entity(parser):
    flow = ["Take the milk out of the fridge", "Heat it", "Pour it into a mug"]
    pour = parser.parse_flow(flow).frames[2]
    fluid = pour.role("Fluid")
    assert fluid.rule == "pronoun" and fluid.refers_to.item == 0
    assert flow[0][slice(*fluid.refers_to.span)] == "the milk"


def test_a_stated_need_before_a_request_is_a_desire(parser):
    assert parser.parse("I'm cold, bring me a sweater.").kind == "desire"
    assert parser.parse("My wrist hurts, please get me an ice pack.").kind == "desire"
    assert parser.parse("Once the guests leave, search the lounge.").kind == "task"


def test_framenet_frame_elements_are_read_and_scored(parser):
    from frameplan.eval.conll import read_conll
    from frameplan.eval.roles import evaluate_framenet_roles

    targets = list(read_conll(api.framenet_conll("test")))
    assert sum(len(t.elements) for t in targets) > 10_000
    first = next(t for t in targets if t.lu == "contribution.n")
    assert [(n, " ".join(first.words[a:b])) for n, a, b in first.elements] == [
        ("Donor", "Your"), ("Recipient", "to Goodwill")]
    result = evaluate_framenet_roles(parser, targets[:400])
    assert result["targets"] > 50
    assert result["head"]["f1"] > 40 and result["exact"]["f1"] > 30


def test_household_senses_of_ambiguous_nouns():
    tax = load_taxonomy()
    assert "Food" in tax.classes_of("carrot")  # the vegetable, not the root
    assert "Food" in tax.classes_of("cherry")  # the fruit, not the wood
    assert "Switchable_Obj" in tax.classes_of("iron")  # the appliance, not the tool
    assert "Animal" in tax.classes_of("dog") and "Person" not in tax.classes_of("dog")
    assert "Room" in tax.classes_of("cellar")
    assert "Food" in tax.classes_of("cookies") and "Person" not in tax.classes_of("cookies")
    assert "Switchable_Obj" in tax.classes_of("dryer")
    assert "Female" in tax.classes_of("grandma") and "Male" in tax.classes_of("uncle")


def test_a_window_closed_again_is_a_portal(parser):
    from frameplan.types import FramePrediction

    steps = ["Open the window", "Water the plants on the windowsill", "Close"]
    docs = [parser.nlp(t) for t in steps]
    gold = [("Open", "Closure", "open.v"), ("Water", "Cause_to_be_wet", "water.v"),
            ("Close", "Closure", "close.v")]
    preds = [[FramePrediction(parser.identifier.target_at(doc, (0, len(word)), lu), frame,
                              lu, 1.0, ())]
             for doc, (word, frame, lu) in zip(docs, gold, strict=True)]
    close = parser.parse_docs(docs, predictions=preds).frames[2]
    assert close.role("Container_portal").text == "the window"
    assert close.role("Container_portal").recovered_from.item == 0
    assert close.role("Containing_object") is None


def test_personal_pronouns_agree_in_gender(parser):
    flow = ["Take the newspaper to Grandpa", "Ask Grandma if she wants tea",
            "Bring him his glasses"]
    goal = parser.parse_flow(flow).frames[-1].role("Goal")
    assert flow[0][slice(*goal.refers_to.span)] == "Grandpa"
    flow = ["Find Mrs. Lee in the garden", "Tell Mr. Park that lunch is ready",
            "Bring her a hat"]
    goal = parser.parse_flow(flow).frames[-1].role("Goal")
    assert goal.refers_to.item == 0


def test_a_recovered_role_is_an_antecedent(parser):
    flow = ["Take the kettle off the stove", "Fill with fresh water", "Put it back"]
    parsed = parser.parse_flow(flow)
    assert parsed.frames[1].role("Goal").rule == "recovered"
    theme = parsed.frames[2].role("Theme")
    assert theme.refers_to.item == 0 and flow[0][slice(*theme.refers_to.span)] == "the kettle"


def test_there_may_be_a_container_and_is_rather_a_pp_object(parser):
    goal = parser.parse_flow(["Put the letters in the basket",
                              "Leave the stamps there too"]).frames[1].role("Goal")
    assert goal.refers_to.item == 0 and goal.cls in ("Containable_Obj", "Location")
    flow = ["take the bag to the garage", "leave it there"]
    goal = parser.parse_flow(flow).frames[1].role("Goal")
    assert flow[0][slice(*goal.refers_to.span)] == "the garage"


def test_a_pronoun_may_stand_for_a_noun_in_its_own_frames_time_clause(parser):
    parsed = parser.parse("When the plumber arrives, show him to the bathroom.")
    show = next(f for f in parsed.frames if f.frame == "Cotheme")
    him = show.role("Cotheme")
    assert parsed.texts[0][slice(*him.refers_to.span)] == "the plumber"


def test_household_nouns_the_tagger_or_wordnet_misread(parser):
    """A common noun tagged as a person's name, WordNet's adjective-noun words and
    household linens: each once led a pronoun or a recovered role astray."""
    bin_flow = parser.parse_flow(["Open the recycling bin", "Put the cans in"])
    opened, put = bin_flow.frames
    assert opened.role("Containing_object").cls != "Person"
    assert put.role("Goal").rule == "recovered" and put.role("Goal").text.endswith("bin")
    remote = parser.parse_flow(["Go to the living room", "Look for the remote control",
                                "Bring it to me"])
    assert remote.frames[2].role("Theme").synset == "remote_control.n.01"
    linens = parser.parse_flow(["Open the linen closet", "Take two pillowcases",
                                "Put them on the bed"])
    them = linens.frames[2].role("Theme")
    a, b = them.refers_to.span
    assert linens.texts[them.refers_to.item][a:b] == "two pillowcases"  # not the "linen"
    # a door keeps being a door: WordNet's "back door" is a secret way in
    door = parser.parse("Close the back door").frames[0]
    assert door.role("Container_portal") is not None
    # a lower-case name WordNet does not know is still a person
    assert parser.parse("give lucas the cup").frames[0].role("Recipient").cls == "Person"


def test_a_can_ending_a_noun_phrase_is_the_noun_not_the_modal(parser):
    # the tagger reads "can" as a modal: "empty the trash can" emptied "the trash", a
    # search that ran out of time, and "take the watering can" took "the watering"
    for text, role, wanted in (("Empty the trash can", "Source", "the trash can"),
                               ("Take the watering can", "Theme", "the watering can"),
                               ("Put the bag in the trash can", "Goal", "in the trash can")):
        element = parser.parse(text).frames[0].role(role)
        assert element is not None and element.text == wanted, (text, element)
    # a modal before its verb stays one
    assert parser.parse("the robot can open the door").frames[0].frame == "Closure"


def test_bare_nouns_after_to_and_pronoun_pps(parser):
    """Determiner-less goals that spaCy's small model reads as infinitives ("to toaster"),
    and a PP with a pronoun object it hangs on the verb's object."""
    for text, noun in (("walk to toaster", "toaster"), ("run to fridge", "fridge"),
                       ("walk to towel", "towel"), ("take the cup to grandma", "grandma")):
        goal = parser.parse(text).frames[0].role("Goal")
        assert goal is not None and goal.text == f"to {noun}", text
    # an infinitive stays one: sleeping is no place, and "cook" is a verb FrameNet has
    assert parser.parse("go to sleep").frames[0].role("Goal") is None
    assert parser.parse("go to cook").frames[0].role("Goal") is None
    dry = parser.parse("dry the plates with it").frames[0]
    assert dry.role("Dryee").text == "the plates" and dry.role("Instrument").text == "with it"


def test_a_command_verb_read_as_an_auxiliary_is_the_verb(parser):
    """spaCy's small model reads "get grandpa a blanket" with "grandpa" as the verb; the
    first word is a verb FrameNet knows and "grandpa" none, so the command is repaired."""
    for text in ("get grandpa a blanket", "fetch grandpa a blanket"):
        (frame,) = parser.parse(text).frames
        assert frame.frame in ("Getting", "Bringing"), (text, frame.frame)
        said = roles(frame)
        assert said.pop("Theme") == "a blanket" and list(said.values()) == ["grandpa"], text
    (hand,) = parser.parse("hand grandma the remote").frames  # "hand" a compound
    assert roles(hand) == {"Recipient": "grandma", "Theme": "the remote"}
    # "close every window": "close" an adjective of the root noun, before its determiner
    (close,) = parser.parse("close every window").frames
    assert close.frame == "Closure" and roles(close) == {"Container_portal": "every window"}
    # a real verb after the first word stays the verb
    assert parser.parse("go get the blanket").frames[-1].role("Theme").text == "the blanket"


def test_a_gapped_verb_is_said_again(parser):
    """"put the cup on the table and the plate in the sink" is two placings; a coordinated
    object with one complement for both stays one command."""
    two = parser.parse("bring the letters to dad and the newspaper to grandpa")
    assert [roles(f) for f in two.frames] == [
        {"Theme": "the letters", "Goal": "to dad"},
        {"Theme": "the newspaper", "Goal": "to grandpa"}]
    assert [c.text for c in two.clauses] == ["bring the letters to dad",
                                             "bring the newspaper to grandpa"]
    (one,) = parser.parse("put the cup and the plate in the sink").frames
    assert roles(one) == {"Theme": "the cup and the plate", "Goal": "in the sink"}


def test_frame_words_and_parts_of_wordnet_names_are_no_entities(parser):
    """A one-word step the tagger makes a noun ("Slice.") is a predicate; "washing" in
    "the washing machine" and a lower-case noun after an article tagged as a name ("the
    kitchen bin") are parts of an entity, not entities of their own: each once took a
    recovered role."""
    muffin = {"id": "m", "type": "task", "flow": ["Take a muffin from the basket", "Slice.",
                                                 "Toast.", "Put it on a plate"],
              "frames": [  # gold frames: frame identification misses one-word steps
                  {"item": 0, "frame": "Taking", "lu": "take.v", "target": "Take",
                   "elements": {"Theme": "a muffin", "Source": "from the basket"}},
                  {"item": 1, "frame": "Cutting", "lu": "slice.v", "target": "Slice",
                   "elements": {}, "recovered": {"Item": {"item": 0, "span": "muffin"}}},
                  {"item": 2, "frame": "Apply_heat", "lu": "toast.v", "target": "Toast",
                   "elements": {}, "recovered": {"Food": {"item": 0, "span": "muffin"}}},
                  {"item": 3, "frame": "Placing", "lu": "put.v", "target": "Put",
                   "elements": {"Theme": "it", "Goal": "on a plate"},
                   "refers": {"Theme": {"item": 0, "span": "a muffin"}}}]}
    scores = evaluate_flows(parser, [muffin])
    assert scores["errors"] == [] and scores["recovery"]["n"] == 2
    laundry = parser.parse("Take the socks out of the washing machine and put in the basket.")
    assert laundry.frames[1].role("Theme").text == "the socks"
    trash = parser.parse("Open the kitchen bin, take out the full bag and carry it outside.")
    source = trash.frames[1].role("Source")
    assert source is not None and source.rule == "recovered" and source.text.endswith("bin")


def test_a_time_for_heating_is_a_duration_and_a_person_a_beneficiary(parser):
    fry = parser.parse_flow(["Put the salmon in the frying pan", "Fry for four minutes"])
    assert roles(fry.frames[1])["Duration"] == "for four minutes"
    assert roles(parser.parse("Fry an egg for Grandpa.").frames[0])["Beneficiary"] == \
        "for Grandpa"


def test_a_part_of_food_said_without_the_food_refers_to_it(parser):
    flow = parser.parse_flow(["take the cake out of the fridge", "cut a piece",
                              "put it on a plate"])
    piece = flow.frames[1].role("Item")
    assert piece.cls == "Food" and flow.texts[0][slice(*piece.refers_to.span)] == "the cake"
    sliced = parser.parse_flow(["cut the bread into slices", "put the slices on a plate"])
    theme = sliced.frames[1].role("Theme")  # the bread, not the "slices" of the PP
    assert sliced.texts[0][slice(*theme.refers_to.span)] == "the bread"
    # with "of" the part names its own food
    assert parser.parse("bring me a piece of cake").frames[0].role("Theme").refers_to is None


def test_a_plural_pronoun_agrees_before_it_fits(parser):
    """Number agreement first: a plural mentioned before is the antecedent of "them" even
    when a singular container fits the role better."""
    flow = parser.parse_flow(["Put some ice cubes in a glass", "Pour the cola over them"])
    goal = flow.frames[1].role("Goal")
    assert flow.texts[0][slice(*goal.refers_to.span)] == "some ice cubes"
    lego = parser.parse_flow(["Pick up the lego", "Put them in the box"])  # no plural before
    assert lego.texts[0][slice(*lego.frames[1].role("Theme").refers_to.span)] == "the lego"


@pytest.mark.parametrize("text, theme, goal", [
    ("move the apple to the kitchen table", "the apple", "to the kitchen table"),
    ("move the remote onto the counter", "the remote", "onto the counter"),
    ("drop the keys on the table", "the keys", "on the table"),
    ("push the chair under the table", "the chair", "under the table"),
    # which cup, then where it goes: spaCy hangs both PPs on the verb
    ("move the cup on the table to the sink", "the cup on the table", "to the sink"),
])
def test_moving_a_thing_somewhere_is_caused_motion(parser, text, theme, goal):
    # "move X to Y" was Motion (the robot moving itself, X its Theme), and a locative PP
    # of the object ("the keys on the table") stayed inside the Theme
    f = parser.parse(text).frames[0]
    assert f.frame == "Cause_motion"
    assert roles(f) == {"Theme": theme, "Goal": goal}


def test_moving_oneself_is_still_motion(parser):
    for text in ("move to the kitchen", "move closer to the sofa"):
        assert parser.parse(text).frames[0].frame == "Motion"


def test_a_place_phrase_wins_over_a_place_adverb(parser):
    f = parser.parse("place the novel back on the bookcase").frames[0]
    assert f.frame == "Placing" and roles(f) == {"Theme": "the novel",
                                                 "Goal": "on the bookcase"}


@pytest.mark.parametrize("text, frame, elements", [
    # spaCy reads a command's "lay" as the past tense of "lie" (Being_located)
    ("lay the towel on the bed", "Placing", {"Theme": "the towel", "Goal": "on the bed"}),
    # "leave X somewhere" puts it there; "leave the kitchen" is still Departing
    ("leave the newspaper on the sofa", "Placing", {"Theme": "the newspaper",
                                                    "Goal": "on the sofa"}),
    ("leave the kitchen", "Departing", {"Source": "the kitchen"}),
    # "return X to a place" puts it back there (it was Arriving, X its Goal)
    ("return the novel to the bookcase", "Placing", {"Theme": "the novel",
                                                     "Goal": "to the bookcase"}),
    ("return to the kitchen", "Arriving", {"Goal": "to the kitchen"}),
])
def test_household_senses_of_lay_leave_and_return(parser, text, frame, elements):
    f = parser.parse(text).frames[0]
    assert f.frame == frame and roles(f) == elements


def test_it_may_stand_for_a_plural_thing_when_nothing_singular_came_before(parser):
    # "find the keys and give it to me" failed: "it" agreed with nothing mentioned
    text = "find the keys and give it to me"
    theme = parser.parse(text).frames[1].role("Theme")
    assert theme.rule == "pronoun"
    start, end = theme.refers_to.span
    assert text[start:end] == "the keys"
    # with a singular thing before it, "it" is that thing, not the plural one
    text = "take the keys to the kitchen, find the cup and put it in the sink"
    theme = parser.parse(text).frames[-1].role("Theme")
    start, end = theme.refers_to.span
    assert text[start:end] == "the cup"


def test_the_person_told_is_not_part_of_the_news(parser):
    """spaCy's small model reads "tell her dinner is ready" with "her dinner" as the
    object; the reported clause has no subject, so "dinner" is its subject and "her" (or
    a name before it) the person told."""
    for text, person in (("tell her dinner is ready", "her"),
                         ("tell Rose dinner is ready", "Rose"),
                         ("tell Lucas his dinner is ready", "Lucas"),
                         ("tell him the food is ready", "him")):
        (frame,) = parser.parse(text).frames
        said = roles(frame)
        assert frame.frame == "Telling" and said["Addressee"] == person, (text, said)
        assert said["Message"] == text.split(" ", 2)[2], (text, said)


def test_a_vessel_of_a_drink_poured_is_where_the_drink_goes(parser):
    # "pour a glass of milk": the milk flows, into the glass (the taxonomy's vessel of
    # Cause_fluidic_motion); the Fluid had been "a glass of milk" and the Goal unsaid
    f = parser.parse("pour a glass of milk").frames[0]
    assert f.frame == "Cause_fluidic_motion" and roles(f) == {"Fluid": "milk", "Goal": "a glass"}
    assert f.role("Goal").rule.startswith("vessel:")
    # the person served is no place to pour into ("pour me ...": the Goal had been "me")
    assert roles(parser.parse("pour me a glass of juice").frames[0]) == {
        "Fluid": "juice", "Goal": "a glass"}
    # a place said keeps the phrase one thing, and other frames read it as the drink
    assert roles(parser.parse("pour a glass of milk into the jug").frames[0]) == {
        "Fluid": "a glass of milk", "Goal": "into the jug"}
    assert roles(parser.parse("bring me a glass of milk").frames[0])["Theme"] == \
        "a glass of milk"


def test_the_person_a_drink_is_poured_for_is_no_place(parser):
    assert roles(parser.parse("pour me some juice").frames[0]) == {"Fluid": "some juice"}
