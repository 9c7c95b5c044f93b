"""Questions about the robot's past: parsing, the causal log, answers, the LLM and its fact guard."""

from __future__ import annotations

from typing import TYPE_CHECKING

from review_app.faces import lazy_face

if TYPE_CHECKING:
    from .answer import Answer as Answer
    from .answer import ask as ask
    from .answer import memory_lexicon as memory_lexicon
    from .classifiers import Evaluation as Evaluation
    from .classifiers import TextClassifier as TextClassifier
    from .classifiers import evaluate as evaluate
    from .classifiers import event_classifier as event_classifier
    from .classifiers import kind_of_label as kind_of_label
    from .classifiers import load_examples as load_examples
    from .classifiers import role_classifier as role_classifier
    from .explanation import Cause as Cause
    from .explanation import Provenance as Provenance
    from .explanation import RawExplanation as RawExplanation
    from .explanation import explain_event as explain_event
    from .facts import FactAnswer as FactAnswer
    from .facts import answer_fact as answer_fact
    from .facts import where_from_memory as where_from_memory
    from .guard import GuardResult as GuardResult
    from .guard import check_rephrasing as check_rephrasing
    from .guard_words import GuardWords as GuardWords
    from .guard_words import load_guard_words as load_guard_words
    from .guard_words import stem as stem
    from .llm import Generation as Generation
    from .llm import LlamaRefiner as LlamaRefiner
    from .llm import LLMUnavailableError as LLMUnavailableError
    from .llm import PromptTooLongError as PromptTooLongError
    from .llm import default_model_path as default_model_path
    from .llm import default_threads as default_threads
    from .llm import llama_available as llama_available
    from .llm import load_refiner as load_refiner
    from .llm import resolve_model as resolve_model
    from .plan import CausalLink as CausalLink
    from .plan import Step as Step
    from .plan import explain_step as explain_step
    from .plan import plan_links as plan_links
    from .plan import steps_from_records as steps_from_records
    from .prompt import Refiner as Refiner
    from .prompt import first_person as first_person
    from .prompt import refine as refine
    from .prompt import template_answer as template_answer
    from .prompt import tidy as tidy
    from .questions import ROLES as ROLES
    from .questions import Anchor as Anchor
    from .questions import LevelChoice as LevelChoice
    from .questions import Lexicon as Lexicon
    from .questions import ParsedQuestion as ParsedQuestion
    from .questions import narration_levels as narration_levels
    from .questions import parse_question as parse_question
    from .semantic_memory import EventDescription as EventDescription
    from .semantic_memory import SemanticMemory as SemanticMemory
    from .semantic_memory import load_semantic_memory as load_semantic_memory
    from .time_expressions import TimeWindow as TimeWindow
    from .time_expressions import resolve_time as resolve_time

__all__ = [
    "Anchor",
    "Answer",
    "CausalLink",
    "Cause",
    "Evaluation",
    "EventDescription",
    "FactAnswer",
    "Generation",
    "GuardResult",
    "GuardWords",
    "LLMUnavailableError",
    "LevelChoice",
    "Lexicon",
    "LlamaRefiner",
    "ParsedQuestion",
    "PromptTooLongError",
    "Provenance",
    "ROLES",
    "RawExplanation",
    "Refiner",
    "SemanticMemory",
    "Step",
    "TextClassifier",
    "TimeWindow",
    "answer_fact",
    "ask",
    "check_rephrasing",
    "default_model_path",
    "default_threads",
    "evaluate",
    "event_classifier",
    "explain_event",
    "explain_step",
    "first_person",
    "kind_of_label",
    "llama_available",
    "load_examples",
    "load_guard_words",
    "load_refiner",
    "load_semantic_memory",
    "memory_lexicon",
    "narration_levels",
    "parse_question",
    "plan_links",
    "refine",
    "resolve_model",
    "resolve_time",
    "role_classifier",
    "stem",
    "steps_from_records",
    "template_answer",
    "tidy",
    "where_from_memory",
]

# Each name is imported from its module on first use (PEP 562), so importing the
# package costs nothing until a name is used.
__getattr__, __dir__ = lazy_face(
    __name__,
    {
        ".answer": ("Answer", "ask", "memory_lexicon"),
        ".classifiers": (
            "Evaluation",
            "TextClassifier",
            "evaluate",
            "event_classifier",
            "kind_of_label",
            "load_examples",
            "role_classifier",
        ),
        ".explanation": ("Cause", "Provenance", "RawExplanation", "explain_event"),
        ".facts": ("FactAnswer", "answer_fact", "where_from_memory"),
        ".guard": ("GuardResult", "check_rephrasing"),
        ".guard_words": ("GuardWords", "load_guard_words", "stem"),
        ".llm": (
            "Generation",
            "LlamaRefiner",
            "LLMUnavailableError",
            "PromptTooLongError",
            "default_model_path",
            "default_threads",
            "llama_available",
            "load_refiner",
            "resolve_model",
        ),
        ".plan": ("CausalLink", "Step", "explain_step", "plan_links", "steps_from_records"),
        ".prompt": ("Refiner", "first_person", "refine", "template_answer", "tidy"),
        ".questions": (
            "ROLES",
            "Anchor",
            "LevelChoice",
            "Lexicon",
            "ParsedQuestion",
            "narration_levels",
            "parse_question",
        ),
        ".semantic_memory": ("EventDescription", "SemanticMemory", "load_semantic_memory"),
        ".time_expressions": ("TimeWindow", "resolve_time"),
    },
    __all__,
)
