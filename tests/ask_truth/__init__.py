"""A question set over a generated multi-day memory, with truth computed from the episode files alone.

:mod:`.build` simulates the episodes (MCAP files) and ingests them into a memory;
:mod:`.truth` reads the MCAP files back with the episode reader and computes
facts from plan steps, object states and causal events directly (no parser, no
memory, no segmenter); :mod:`.questions` expands ``questions.toml`` into
questions with their truth and grades answers.
"""
