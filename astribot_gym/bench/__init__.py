"""`astribot-bench`: the paper's success-rate table for scripted experts or trained policies."""
